// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace radar_extract::cfar::detail {

/// Counts of the 8-bit levels in a sliding window.
using level_counts = std::array<std::uint32_t, 256>;

/// Adds the bytes [p, p + n) to the counts, four a step (a fill or slide of the histogram
/// is a stream of these increments; the loop's own instructions were a third of them).
inline void add_levels(level_counts& count, const std::uint8_t* p, std::size_t n) noexcept {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    ++count[p[i]];
    ++count[p[i + 1]];
    ++count[p[i + 2]];
    ++count[p[i + 3]];
  }
  for (; i < n; ++i) ++count[p[i]];
}

/// Removes the bytes [p, p + n) from the counts, four a step. A count may wrap below zero
/// for a while when a caller removes a run before adding one (unsigned: the sum stays exact).
inline void remove_levels(level_counts& count, const std::uint8_t* p, std::size_t n) noexcept {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    --count[p[i]];
    --count[p[i + 1]];
    --count[p[i + 2]];
    --count[p[i + 3]];
  }
  for (; i < n; ++i) --count[p[i]];
}

/// @brief Cursor on the level holding one rank of a level_counts window; exact and O(1)
/// amortised per window step. Invariant: below <= rank < below + count[level].
/// With `Sums`, also tracks the sum of the values below `level`, so S(r), the sum of the r
/// smallest values, is available in O(1) (trimmed means).
template <bool Sums>
struct rank_cursor {
  std::size_t rank = 0;
  std::size_t level = 0;
  std::size_t below = 0;  ///< window elements at levels < level
  double sum = 0.0;       ///< their sum (Sums only)
  double err = 0.0;       ///< sum of |partial sums|: rounding error of `sum` <= err * 2^-53

  void reset(std::size_t r) noexcept {
    rank = r;
    level = 0;
    below = 0;
    sum = 0.0;
    err = 0.0;
  }
  void on_add(std::uint8_t l, const std::array<double, 256>& v) noexcept {
    const bool lower = l < level;
    below += lower ? 1U : 0U;
    if constexpr (Sums) {
      sum += lower ? v[l] : 0.0;
      err += lower ? std::abs(sum) : 0.0;
    }
  }
  void on_remove(std::uint8_t l, const std::array<double, 256>& v) noexcept {
    const bool lower = l < level;
    below -= lower ? 1U : 0U;
    if constexpr (Sums) {
      sum -= lower ? v[l] : 0.0;
      err += lower ? std::abs(sum) : 0.0;
    }
  }
  /// Moves down until `level` is a lower bound of the level holding `rank` again
  /// (below <= rank); the cheap half of settle(), enough for the OS/TM pre-screen.
  void settle_down(const level_counts& count, const std::array<double, 256>& v) noexcept {
    while (rank < below) {
      --level;
      below -= count[level];
      if constexpr (Sums) {
        sum -= static_cast<double>(count[level]) * v[level];
        err += 2.0 * std::abs(sum);
      }
    }
  }
  /// settle_down() with one level of room: a bound that sits exactly on the boundary is
  /// pushed over by the next cell entering below it, so after a move it goes one level
  /// further (still a lower bound; fewer, less predictable moves).
  void settle_down_with_room(const level_counts& count, const std::array<double, 256>& v) noexcept {
    if (rank < below) {
      settle_down(count, v);
      if (level > 0) {
        --level;
        below -= count[level];
        if constexpr (Sums) {
          sum -= static_cast<double>(count[level]) * v[level];
          err += 2.0 * std::abs(sum);
        }
      }
    }
  }
  /// Moves back onto the level holding `rank` (a few steps for a sliding window).
  void settle(const level_counts& count, const std::array<double, 256>& v) noexcept {
    settle_down(count, v);
    while (rank >= below + count[level]) {
      below += count[level];
      if constexpr (Sums) {
        sum += static_cast<double>(count[level]) * v[level];
        err += 2.0 * std::abs(sum);
      }
      ++level;
    }
  }
  /// Recomputes `sum` from the counts, dropping the residue of values that passed by.
  void resync(const level_counts& count, const std::array<double, 256>& v) noexcept {
    sum = 0.0;
    err = 0.0;
    for (std::size_t l = 0; l < level; ++l) {
      sum += static_cast<double>(count[l]) * v[l];
      err += 2.0 * sum;
    }
  }
  /// Sum of the `r` smallest values, for r in [below, below + count[level]].
  [[nodiscard]] double smallest_sum(std::size_t r,
                                    const std::array<double, 256>& v) const noexcept {
    return sum + static_cast<double>(r - below) * v[level];
  }
};

/// Sum of the values with ranks [first, last), starting from the level holding `first`
/// with `below` elements under it. One addition per rank, in rank order from 0.0: the same
/// operations, so the same bits, as summing the sorted window (what the plain estimator
/// does), hence no near-tie re-check is needed on the ranked path.
/// Branch-light: per chunk of ranks, the level walk only marks the rank where each level
/// starts; a running max turns the marks into each rank's level (levels ascend), so the
/// only data-dependent branch is the walk's exit.
[[nodiscard]] inline double ranked_sum(const level_counts& count, const std::array<double, 256>& v,
                                       std::size_t level, std::size_t below, std::size_t first,
                                       std::size_t last) noexcept {
  constexpr std::size_t chunk = 32;
  double s = 0.0;
  std::size_t top = below + count[level];  // ranks [.., top) lie at levels <= level
  for (std::size_t r0 = first; r0 < last; r0 += chunk) {
    const std::size_t m = last - r0 < chunk ? last - r0 : chunk;
    while (top <= r0) top += count[++level];
    std::array<std::uint8_t, chunk> start{};  // 0: same level as the rank before
    start[0] = static_cast<std::uint8_t>(level);
    while (top < r0 + m) {
      ++level;
      start[top - r0] = static_cast<std::uint8_t>(level);  // empty levels are overwritten
      top += count[level];
    }
    std::uint8_t at = 0;
    for (std::size_t i = 0; i < m; ++i) {
      at = std::max(at, start[i]);
      s += v[at];
    }
  }
  return s;
}

}  // namespace radar_extract::cfar::detail
