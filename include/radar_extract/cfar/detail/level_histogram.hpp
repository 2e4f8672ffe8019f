// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace radar_extract::cfar::detail {

/// Sliding histogram of 8-bit levels with a cursor on the level holding one rank.
/// Invariant of the cursor: below <= rank < below + count[level].
struct level_histogram {
  std::array<std::uint32_t, 256> count{};
  std::size_t rank = 0;
  std::size_t level = 0;
  std::size_t below = 0;  ///< elements at levels < level

  void reset(std::size_t r) noexcept {
    count.fill(0);
    rank = r;
    level = 0;
    below = 0;
  }
  void add(std::uint8_t l) noexcept {
    ++count[l];
    if (l < level) ++below;
  }
  void remove(std::uint8_t l) noexcept {
    --count[l];
    if (l < level) --below;
  }
  /// Moves the cursor back onto the level holding `rank` (few steps for a sliding window).
  void settle() noexcept {
    while (rank < below) {
      --level;
      below -= count[level];
    }
    while (rank >= below + count[level]) {
      below += count[level];
      ++level;
    }
  }
  /// Mean of the values with ranks [rank, last); the cursor must be settled.
  [[nodiscard]] double mean_to(std::size_t last,
                               const std::array<double, 256>& value) const noexcept {
    double s = 0.0;
    std::size_t r = rank;
    std::size_t b = below;
    std::size_t l = level;
    while (r < last) {
      const std::size_t top = b + count[l] < last ? b + count[l] : last;
      s += static_cast<double>(top - r) * value[l];
      r = top;
      b += count[l];
      ++l;
    }
    return s / static_cast<double>(last - rank);
  }
};

}  // namespace radar_extract::cfar::detail
