// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include <radar_extract/cfar/cell_state.hpp>

namespace radar_extract::cfar::detail {

/// Index of the first cell at or after i that is not `clear` (states.size() if none);
/// most cells are clear, so test eight at a time.
[[nodiscard]] inline std::size_t next_marked(std::span<const cell_state> states,
                                             std::size_t i) noexcept {
  static_assert(sizeof(cell_state) == 1 && static_cast<int>(cell_state::clear) == 0);
  const std::size_t n = states.size();
  while (i + 8 <= n) {
    std::uint64_t word = 0;
    std::memcpy(&word, states.data() + i, 8);
    if (word != 0) break;
    i += 8;
  }
  while (i < n && states[i] == cell_state::clear) ++i;
  return i;
}

}  // namespace radar_extract::cfar::detail
