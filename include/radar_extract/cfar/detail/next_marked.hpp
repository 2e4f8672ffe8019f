// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include <radar_extract/cfar/cell_state.hpp>

namespace radar_extract::cfar::detail {

/// Index of the first `detected` cell at or after i (states.size() if none). With no run
/// open, `clear` and `skipped` cells are alike; most cells are, so test eight at a time.
[[nodiscard]] inline std::size_t next_marked(std::span<const cell_state> states,
                                             std::size_t i) noexcept {
  static_assert(sizeof(cell_state) == 1 && static_cast<int>(cell_state::detected) == 1 &&
                static_cast<int>(cell_state::clear) == 0 &&
                static_cast<int>(cell_state::skipped) == 2);
  const std::size_t n = states.size();
  while (i + 8 <= n) {
    std::uint64_t word = 0;
    std::memcpy(&word, states.data() + i, 8);
    if ((word & 0x0101010101010101ULL) != 0) break;  // a detected byte has bit 0 set
    i += 8;
  }
  while (i < n && states[i] != cell_state::detected) ++i;
  return i;
}

}  // namespace radar_extract::cfar::detail
