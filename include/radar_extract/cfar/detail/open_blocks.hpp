// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include <radar_extract/cfar/detail/order_prescreen.hpp>
#include <radar_extract/cfar/detail/span_below.hpp>
#include <radar_extract/detail/simd/batch.hpp>
#include <radar_extract/detail/simd/cpu.hpp>

namespace radar_extract::cfar::detail {

/// @brief The block screen's per-level entries for open_blocks(), built once per pre-screen:
/// for the strongest CUT level m of a block, the span's bytes below `need = block_from[m]` are
/// counted as the saturating x - top[m] == 0 (top = need - 1, clamped to [0, 254]), and the
/// block is decided when that count is below `limit[m]`: first + 1, or 0 for `need` > 255
/// (never), or more than any span for `need` 0 (always), so that no case needs a branch.
struct block_levels {
  std::size_t first = 0;
  std::array<std::uint8_t, 256> top{};
  std::array<std::uint32_t, 256> limit{};
};

/// block_levels of the pre-screen `p` and lowest rank `first`.
[[nodiscard]] inline block_levels make_block_levels(const order_prescreen& p,
                                                    std::size_t first) noexcept {
  block_levels t;
  t.first = first;
  for (std::size_t m = 0; m < 256; ++m) {
    const unsigned need = p.block_from[m];
    t.top[m] = static_cast<std::uint8_t>(need == 0 ? 0U : (need > 255 ? 254U : need - 1));
    t.limit[m] =
        need == 0 ? 0xFFFFFFFFU : (need > 255 ? 0U : static_cast<std::uint32_t>(first + 1));
  }
  return t;
}

#if defined(__x86_64__) || defined(__i386__)
/// open_blocks() in AVX2 for spans of 33 to 32 * 255 bytes, two blocks a step: their
/// strongest CUTs (one 32-byte in-lane reduction), their entries, their spans' bytes below
/// those counted (span_below_avx2), without a data-dependent branch.
template <std::size_t Whole>
__attribute__((target("avx2"))) inline std::uint64_t open_blocks_avx2(const block_levels& t,
                                                                      const std::uint8_t* b,
                                                                      std::size_t j0,
                                                                      std::size_t count,
                                                                      std::size_t reach) noexcept {
  constexpr std::size_t w = prescreen_block;
  const std::size_t len = 2 * reach + w;
  const __m256i tail = span_tail_avx2(len);
  std::uint64_t open = 0;
  std::size_t k = 0;
  for (; k + 2 <= count; k += 2) {
    const std::uint8_t* cuts = b + j0 + k * w;
    __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(cuts));
    m = _mm256_max_epu8(m, _mm256_srli_si256(m, 8));
    m = _mm256_max_epu8(m, _mm256_srli_si256(m, 4));
    m = _mm256_max_epu8(m, _mm256_srli_si256(m, 2));
    m = _mm256_max_epu8(m, _mm256_srli_si256(m, 1));
    const auto m0 = static_cast<std::uint8_t>(_mm256_extract_epi8(m, 0));
    const auto m1 = static_cast<std::uint8_t>(_mm256_extract_epi8(m, 16));
    const __m256i s0 = span_below_avx2<Whole>(cuts - reach, len,
                                              _mm256_set1_epi8(static_cast<char>(t.top[m0])), tail);
    const __m256i s1 = span_below_avx2<Whole>(cuts + w - reach, len,
                                              _mm256_set1_epi8(static_cast<char>(t.top[m1])), tail);
    // lanes [s0 01, s1 01, s0 23, s1 23] -> [s0, s1]
    const __m256i u =
        _mm256_add_epi64(_mm256_unpacklo_epi64(s0, s1), _mm256_unpackhi_epi64(s0, s1));
    const __m128i s = _mm_add_epi64(_mm256_castsi256_si128(u), _mm256_extracti128_si256(u, 1));
    const auto below0 = static_cast<std::uint64_t>(_mm_cvtsi128_si64(s));
    const auto below1 = static_cast<std::uint64_t>(_mm_extract_epi64(s, 1));
    open |= (static_cast<std::uint64_t>(below0 >= t.limit[m0]) |
             static_cast<std::uint64_t>(below1 >= t.limit[m1]) << 1)
            << k;
  }
  if (k < count) {
    const std::uint8_t* cuts = b + j0 + k * w;
    const std::uint8_t m = max_of_16(cuts);
    const std::uint64_t below = sum_lanes_avx2(span_below_avx2<Whole>(
        cuts - reach, len, _mm256_set1_epi8(static_cast<char>(t.top[m])), tail));
    open |= static_cast<std::uint64_t>(below >= t.limit[m]) << k;
  }
  return open;
}
#endif

/// Bit k set for every block k of the `count` (<= 64) blocks of prescreen_block CUTs from j0
/// that block_decided(p, b, j0 + 16 k, reach, t.first) does not decide (t =
/// make_block_levels(p, first)), and clear for
/// the others: the whole row's block screen in one pass before its histogram steps (an AVX2
/// body on a CPU with it for spans over 32 bytes, `path::best`; else detail::block_screen
/// along the blocks). Reads only [j0 - reach, j0 + 16 count + reach).
[[nodiscard]] inline std::uint64_t open_blocks(
    const order_prescreen& p, const block_levels& t, const std::uint8_t* b, std::size_t j0,
    std::size_t count, std::size_t reach,
    radar_extract::detail::simd::path path = radar_extract::detail::simd::path::best) noexcept {
  namespace simd = radar_extract::detail::simd;
#if defined(__x86_64__) || defined(__i386__)
  const std::size_t len = 2 * reach + prescreen_block;
  if (path == simd::path::best && len > 32 && len <= 32 * 255 && simd::cpu_has_avx2_fma()) {
    if (len > 96 && len <= 128) return open_blocks_avx2<3>(t, b, j0, count, reach);
    return open_blocks_avx2<0>(t, b, j0, count, reach);
  }
#endif
  static_cast<void>(path);
  std::uint64_t open = 0;
  block_screen blocks;
  for (std::size_t k = 0; k < count; ++k)
    if (!blocks.decided(p, b, j0 + k * prescreen_block, reach, t.first))
      open |= std::uint64_t{1} << k;
  return open;
}

}  // namespace radar_extract::cfar::detail
