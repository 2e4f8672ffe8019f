// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include <radar_extract/detail/simd/batch.hpp>
#include <radar_extract/detail/simd/bits.hpp>
#include <radar_extract/detail/simd/bytes.hpp>
#include <radar_extract/detail/simd/cpu.hpp>

namespace radar_extract::extractors::detail {

namespace simd = radar_extract::detail::simd;

#if defined(__x86_64__) || defined(__i386__)
/// The bits of the 32 lanes of each of two byte compares, as one 64-bit word.
__attribute__((target("avx2"))) inline std::uint64_t mask64_avx2(__m256i low,
                                                                 __m256i high) noexcept {
  return static_cast<std::uint32_t>(_mm256_movemask_epi8(low)) |
         (std::uint64_t{static_cast<std::uint32_t>(_mm256_movemask_epi8(high))} << 32);
}

/// One 64-byte word of `q` against `t` (a broadcast byte): which bytes are at or above it and
/// which at or below (x >= t iff min(x, t) == t, x <= t iff min(x, t) == x).
struct word_masks {
  std::uint64_t at_least;
  std::uint64_t at_most;
};
__attribute__((target("avx2"))) inline word_masks word_masks_avx2(const std::uint8_t* q,
                                                                  __m256i t) noexcept {
  const __m256i x0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q));
  const __m256i x1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q + 32));
  const __m256i m0 = _mm256_min_epu8(x0, t);
  const __m256i m1 = _mm256_min_epu8(x1, t);
  return {mask64_avx2(_mm256_cmpeq_epi8(m0, t), _mm256_cmpeq_epi8(m1, t)),
          mask64_avx2(_mm256_cmpeq_epi8(m0, x0), _mm256_cmpeq_epi8(m1, x1))};
}

/// at_least_masks() in AVX2: two 32-byte compares a word instead of four 16-byte ones.
__attribute__((target("avx2"))) inline void at_least_masks_avx2(const std::uint8_t* p,
                                                                std::size_t words, std::uint8_t t,
                                                                std::uint64_t* out) noexcept {
  const __m256i threshold = _mm256_set1_epi8(static_cast<char>(t));
  for (std::size_t j = 0; j < words; ++j) out[j] = word_masks_avx2(p + j * 64, threshold).at_least;
}

/// pivot_masks() in AVX2 on whole words: one minimum per 32 bytes serves both compares (the
/// batch loop's two threshold passes cost F1 as coded 3 % more instructions).
__attribute__((target("avx2"))) inline void pivot_masks_avx2(const std::uint8_t* v,
                                                             std::size_t words, std::uint8_t pivot,
                                                             std::uint64_t* below,
                                                             std::uint64_t* above) noexcept {
  const __m256i p = _mm256_set1_epi8(static_cast<char>(pivot));
  for (std::size_t j = 0; j < words; ++j) {
    const word_masks w = word_masks_avx2(v + j * 64, p);
    below[j] = w.at_most;
    above[j] = w.at_least;
  }
}
#endif

/// @brief Bit i of out[j]: whether p[64 j + i] >= t, for the `words` whole 64-byte words of
/// `p` (the mask pass of passing_bytes, for a bit loop after it). On a CPU with AVX2
/// (`path::best`) at_least_masks_avx2 (the same bits), else the batch loop, also for
/// `path::scalar` (a mask is a vector compare; there is no per-byte loop here).
inline void at_least_masks(const std::uint8_t* p, std::size_t words, std::uint8_t t,
                           std::uint64_t* out, simd::path path = simd::path::best) noexcept {
#if defined(__x86_64__) || defined(__i386__)
  if (path == simd::path::best && simd::cpu_has_avx2_fma()) {
    at_least_masks_avx2(p, words, t, out);
    return;
  }
#endif
  using batch = simd::batch<std::uint8_t>;
  constexpr std::size_t w = batch::size;
  static_assert(w <= 64 && 64 % w == 0, "whole blocks per 64-bit word");
  const batch threshold(t);
  for (std::size_t j = 0; j < words; ++j) {
    std::uint64_t mask = 0;
    for (std::size_t b = 0; b < 64; b += w)
      mask |= simd::bits(simd::at_least_u8(batch::load_unaligned(p + j * 64 + b), threshold)) << b;
    out[j] = mask;
  }
}

/// @brief Bit j of below / above: whether v[j] <= / >= `pivot`, for j in [0, m) (the bits
/// past m are cleared). Reads v up to m rounded up to 64. On a CPU with AVX2 (`path::best`)
/// pivot_masks_avx2 (the same bits), else at_least_masks' batch loop (`path::scalar`
/// included) at `pivot` and, complemented, at `pivot + 1`.
inline void pivot_masks(const std::uint8_t* v, std::size_t m, std::uint8_t pivot,
                        std::uint64_t* below, std::uint64_t* above,
                        simd::path path = simd::path::best) noexcept {
  const std::size_t words = (m + 63) / 64;
#if defined(__x86_64__) || defined(__i386__)
  if (path == simd::path::best && simd::cpu_has_avx2_fma()) {
    pivot_masks_avx2(v, words, pivot, below, above);
  } else
#endif
  {
    const auto loop = path == simd::path::best ? simd::path::vector : path;
    at_least_masks(v, words, pivot, above, loop);
    if (pivot == 255) {
      for (std::size_t j = 0; j < words; ++j) below[j] = ~std::uint64_t{0};
    } else {
      at_least_masks(v, words, static_cast<std::uint8_t>(pivot + 1), below, loop);
      for (std::size_t j = 0; j < words; ++j) below[j] = ~below[j];
    }
  }
  if (m % 64 != 0) {
    const std::uint64_t inside = (std::uint64_t{1} << (m % 64)) - 1;
    below[words - 1] &= inside;
    above[words - 1] &= inside;
  }
}

}  // namespace radar_extract::extractors::detail
