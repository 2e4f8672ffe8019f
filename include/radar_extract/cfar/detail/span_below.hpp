// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace radar_extract::cfar::detail {

#if defined(__x86_64__) || defined(__i386__)
/// All-ones in the lanes of the last 32-byte chunk of a span of `len` bytes (loaded at the
/// span's end) that the whole chunks before it did not count.
__attribute__((target("avx2"))) inline __m256i span_tail_avx2(std::size_t len) noexcept {
  static constexpr std::array<std::uint8_t, 64> ramp = [] {
    std::array<std::uint8_t, 64> r{};
    for (std::size_t k = 32; k < 64; ++k) r[k] = 0xFF;
    return r;
  }();
  return _mm256_loadu_si256(
      reinterpret_cast<const __m256i*>(ramp.data() + (len - 32 * ((len - 1) / 32))));
}

/// The psadbw sums (four 64-bit lanes) of the bytes below `top + 1` in the span [s, s + len),
/// 32 < len <= 32 (Whole + 1) (Whole = 0: any len > 32, the chunks in a loop): whole 32-byte
/// chunks, then the last one loaded at the span's end, only its lanes `tail` not yet counted.
template <std::size_t Whole>
__attribute__((target("avx2"))) inline __m256i span_below_avx2(const std::uint8_t* s,
                                                               std::size_t len, __m256i top,
                                                               __m256i tail) noexcept {
  const __m256i zero = _mm256_setzero_si256();
  __m256i acc = zero;
  const std::size_t whole = Whole == 0 ? (len - 1) / 32 : Whole;
  for (std::size_t i = 0; i < whole; ++i) {
    const __m256i x = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s + 32 * i));
    acc = _mm256_sub_epi8(acc, _mm256_cmpeq_epi8(_mm256_subs_epu8(x, top), zero));
  }
  const __m256i x = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s + len - 32));
  acc = _mm256_sub_epi8(acc,
                        _mm256_and_si256(_mm256_cmpeq_epi8(_mm256_subs_epu8(x, top), zero), tail));
  return _mm256_sad_epu8(acc, zero);
}

/// Sum of the four 64-bit lanes.
__attribute__((target("avx2"))) inline std::size_t sum_lanes_avx2(__m256i s4) noexcept {
  const __m128i s2 = _mm_add_epi64(_mm256_castsi256_si128(s4), _mm256_extracti128_si256(s4, 1));
  return static_cast<std::size_t>(_mm_cvtsi128_si64(_mm_add_epi64(s2, _mm_unpackhi_epi64(s2, s2))));
}
#endif

}  // namespace radar_extract::cfar::detail
