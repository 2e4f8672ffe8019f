// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include <radar_extract/detail/simd/batch.hpp>
#include <radar_extract/detail/simd/bytes.hpp>

namespace radar_extract::cfar::detail {

/// Number of bytes below `level` in [p, p + n), level in [0, 256] (256: every byte). The
/// byte-row kernel of the IS exact counts and the OS/TM rank cursor and block screen. One
/// batch of bytes per step (detail/simd/); the last partial step reloads the final batch and
/// counts only its lanes not yet counted, so no byte outside the range is read.
[[nodiscard]] inline std::size_t count_below(
    const std::uint8_t* p, std::size_t n, std::size_t level,
    radar_extract::detail::simd::path path = radar_extract::detail::simd::path::vector) noexcept {
  namespace simd = radar_extract::detail::simd;
  using bytes = simd::batch<std::uint8_t>;
  constexpr std::size_t bw = bytes::size;
  if (level == 0) return 0;
  if (level > 255) return n;
  std::size_t total = 0;
  std::size_t i = 0;
  if (path == simd::path::vector && n >= bw) {
    const bytes top(static_cast<std::uint8_t>(level - 1));  // counts x <= top
    const bytes one(std::uint8_t{1});
    const bytes zero(std::uint8_t{0});
    while (i + bw <= n) {
      bytes acc = zero;  // per-lane counts, at most 255 steps before folding
      const std::size_t stop = std::min(n - n % bw, i + bw * 255);
      for (; i < stop; i += bw)
        acc += xsimd::select(simd::at_least_u8(top, bytes::load_unaligned(p + i)), one, zero);
      total += static_cast<std::size_t>(simd::reduce_sum_u64(simd::sum8_u8(acc)));
    }
    if (const std::size_t rem = n - i; rem > 0) {
      const auto hit = simd::at_least_u8(top, bytes::load_unaligned(p + n - bw)) &&
                       simd::last_lanes_u8<simd::arch>(rem);
      total += static_cast<std::size_t>(
          simd::reduce_sum_u64(simd::sum8_u8(xsimd::select(hit, one, zero))));
    }
    return total;
  }
  for (; i < n; ++i) total += p[i] < level ? 1U : 0U;
  return total;
}

}  // namespace radar_extract::cfar::detail
