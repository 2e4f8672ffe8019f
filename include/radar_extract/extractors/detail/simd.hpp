// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The only place the extractors layer touches xsimd (Debian's 8.1 API).
#include <cstddef>
#include <cstdint>

#include <xsimd/xsimd.hpp>

namespace radar_extract::extractors::detail {

/// Index of the first byte of p[0, n) that is >= t, or n. Skips whole SIMD blocks of weak
/// bins, which is most of a radar row.
[[nodiscard]] inline std::size_t first_at_least(const std::uint8_t* p, std::size_t n,
                                                std::uint8_t t) noexcept {
  using batch = xsimd::batch<std::uint8_t>;
  constexpr std::size_t w = batch::size;
  const batch threshold(t);
  std::size_t i = 0;
  for (; i + w <= n; i += w) {
    if (xsimd::any(batch::load_unaligned(p + i) >= threshold)) break;
  }
  for (; i < n; ++i) {
    if (p[i] >= t) return i;
  }
  return n;
}

}  // namespace radar_extract::extractors::detail
