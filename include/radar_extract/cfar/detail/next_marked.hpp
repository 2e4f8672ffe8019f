// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include <radar_extract/cfar/cell_state.hpp>

namespace radar_extract::cfar::detail {

/// Index of the first `detected` cell at or after i (states.size() if none). With no run
/// open, `clear` and `skipped` cells are alike; most cells are, so test 32 at a time, then
/// eight (a detected byte has bit 0 set; on little-endian machines its word's lowest set bit
/// gives its place).
[[nodiscard]] inline std::size_t next_marked(std::span<const cell_state> states,
                                             std::size_t i) noexcept {
  static_assert(sizeof(cell_state) == 1 && static_cast<int>(cell_state::detected) == 1 &&
                static_cast<int>(cell_state::clear) == 0 &&
                static_cast<int>(cell_state::skipped) == 2);
  constexpr std::uint64_t ones = 0x0101010101010101ULL;
  const std::size_t n = states.size();
  const auto word = [&](std::size_t k) {
    std::uint64_t w = 0;
    std::memcpy(&w, states.data() + k, 8);
    return w & ones;
  };
  while (i + 32 <= n && (word(i) | word(i + 8) | word(i + 16) | word(i + 24)) == 0) i += 32;
  if constexpr (std::endian::native == std::endian::little) {
    for (; i + 8 <= n; i += 8)
      if (const std::uint64_t w = word(i); w != 0)
        return i + static_cast<std::size_t>(std::countr_zero(w)) / 8;
  }
  while (i < n && states[i] != cell_state::detected) ++i;
  return i;
}

}  // namespace radar_extract::cfar::detail
