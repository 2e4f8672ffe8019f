// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include <radar_extract/detail/simd/batch.hpp>
#include <radar_extract/detail/simd/bytes.hpp>
#include <radar_extract/detail/simd/cpu.hpp>
#include <radar_extract/detail/simd/prefetch.hpp>

namespace radar_extract::extractors::detail {

namespace simd = radar_extract::detail::simd;

/// Bytes per group of byte_top_k_row's first pass.
inline constexpr std::size_t byte_group = 128;

#if defined(__x86_64__) || defined(__i386__)
/// One 128-byte group's maxima in 32 lanes (lane j: the bytes at j mod 32).
__attribute__((target("avx2"))) inline __m256i group_max_avx2(const std::uint8_t* q) noexcept {
  const auto* v = reinterpret_cast<const __m256i*>(q);
  return _mm256_max_epu8(_mm256_max_epu8(_mm256_loadu_si256(v), _mm256_loadu_si256(v + 1)),
                         _mm256_max_epu8(_mm256_loadu_si256(v + 2), _mm256_loadu_si256(v + 3)));
}

/// byte_group_maxima() in AVX2 for 16-byte batches: four 32-byte maxima a group instead of
/// eight 16-byte ones, each group's 32 lanes folded to the 16 that the batch loop stores (lane
/// j: the bytes at j mod 16), so that every later step reads the same maxima; two groups a
/// step, folded together by two lane permutes and one max into one 32-byte store.
__attribute__((target("avx2"))) inline __m128i byte_group_maxima_avx2(
    const std::uint8_t* p, std::size_t groups, std::uint8_t* gmax,
    const std::uint8_t* ahead) noexcept {
  static_assert(byte_group == 128 && simd::cache_line == 64, "four loads, two hints a group");
  __m256i m = _mm256_setzero_si256();  // lanes 0-15 and 16-31: two groups' folded maxima
  std::size_t g = 0;
  for (; g + 2 <= groups; g += 2) {
    const std::size_t at = g * byte_group;
    for (std::size_t l = 0; l < 2 * byte_group; l += simd::cache_line)
      simd::prefetch(ahead + at + l, 1);
    const __m256i a = group_max_avx2(p + at);
    const __m256i b = group_max_avx2(p + at + byte_group);
    const __m256i folded = _mm256_max_epu8(_mm256_permute2x128_si256(a, b, 0x20),
                                           _mm256_permute2x128_si256(a, b, 0x31));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(gmax + g * 16), folded);
    m = _mm256_max_epu8(m, folded);
  }
  __m128i m16 = _mm_max_epu8(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
  if (g < groups) {  // an odd last group
    const std::size_t at = g * byte_group;
    for (std::size_t l = 0; l < byte_group; l += simd::cache_line)
      simd::prefetch(ahead + at + l, 1);
    const __m256i a = group_max_avx2(p + at);
    const __m128i folded = _mm_max_epu8(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(gmax + g * 16), folded);
    m16 = _mm_max_epu8(m16, folded);
  }
  return m16;
}
#endif

/// @brief The lane maxima of each of the `groups` whole 128-byte groups of `p`, stored
/// `lanes<uint8_t>` a group at `gmax`, and returned over all of them (zero without a group);
/// the first pass of byte_top_k_row. Each group also asks the cache for its two lines of
/// `ahead` (the next row's bytes: a hint only). On a CPU with AVX2 (`path::best`) and SSE2
/// batches, byte_group_maxima_avx2 (the same maxima); else the batch loop.
[[nodiscard]] inline simd::batch<std::uint8_t> byte_group_maxima(
    const std::uint8_t* p, std::size_t groups, std::uint8_t* gmax, const std::uint8_t* ahead,
    simd::path path = simd::path::best) noexcept {
  using batch = simd::batch<std::uint8_t>;
  constexpr std::size_t w = batch::size;
  constexpr std::size_t per = byte_group / w;
#if defined(__x86_64__) || defined(__i386__)
  if constexpr (w == 16) {
    if (path == simd::path::best && groups > 0 && simd::cpu_has_avx2_fma())
      return batch(byte_group_maxima_avx2(p, groups, gmax, ahead));
  }
#endif
  batch m(std::uint8_t{0});
  for (std::size_t g = 0; g < groups; ++g) {
    const std::uint8_t* q = p + g * byte_group;
    for (std::size_t l = 0; l < byte_group; l += simd::cache_line)
      simd::prefetch(ahead + g * byte_group + l, 1);
    batch gm = batch::load_unaligned(q);
    for (std::size_t b = 1; b < per; ++b) gm = simd::max_u8(gm, batch::load_unaligned(q + b * w));
    gm.store_unaligned(gmax + g * w);
    m = simd::max_u8(m, gm);
  }
  return m;
}

}  // namespace radar_extract::extractors::detail
