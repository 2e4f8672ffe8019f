// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <radar_extract/cfar/fidelity.hpp>
#include <radar_extract/parameter.hpp>

namespace radar_extract::cfar {

/// @brief Half-open range of bins [first, last).
struct bin_span {
  std::size_t first = 0;
  std::size_t last = 0;
  [[nodiscard]] constexpr bool empty() const noexcept { return first >= last; }
  [[nodiscard]] constexpr std::size_t size() const noexcept { return empty() ? 0 : last - first; }
};

/// @brief The authors' column limits, exactly as coded (extractors-as-coded.md §1.4):
/// `mincol = minr/res + lead_shift`, `maxcol = maxr/res - trail_shift` as doubles, each reset
/// (to 0, resp. cols) when outside [0, cols], then the loop `for (int j = mincol; j < maxcol;)`.
/// The range offset is ignored, as in the code. CA/GO/SO/MSCA/IS/VI/BFAR/Cen2019 use
/// `lead_shift = cells + guard + 1`, `trail_shift = cells + guard`; OS/TM the same with guard 0;
/// K-strongest, CFEAR and Cen2018 use 0 and 0.
[[nodiscard]] inline bin_span as_coded_columns(double min_range_m, double max_range_m,
                                               double resolution, std::size_t bin_count,
                                               double lead_shift, double trail_shift) noexcept {
  const auto cols = static_cast<double>(bin_count);
  double mincol = min_range_m / resolution + lead_shift;
  if (mincol > cols || mincol < 0) mincol = 0;
  double maxcol = max_range_m / resolution - trail_shift;
  if (maxcol > cols || maxcol < 0) maxcol = cols;
  // int j = mincol truncates (mincol >= 0 here); j < maxcol stops before ceil(maxcol).
  const auto first = static_cast<std::size_t>(mincol);
  const auto last = static_cast<std::size_t>(std::ceil(maxcol));
  return {first, std::max(first, last)};
}

/// @brief Bins whose range `j*res + offset` lies in [min, max] (the paper's reading).
[[nodiscard]] inline bin_span range_columns(double min_range_m, double max_range_m,
                                            double resolution, double range_offset,
                                            std::size_t bin_count) noexcept {
  const double lo = std::ceil((min_range_m - range_offset) / resolution);
  const double hi = std::floor((max_range_m - range_offset) / resolution) + 1.0;
  const auto cols = static_cast<double>(bin_count);
  const double first = std::clamp(lo, 0.0, cols);
  const double last = std::clamp(hi, first, cols);
  return {static_cast<std::size_t>(first), static_cast<std::size_t>(last)};
}

/// @brief Range gate in metres. In `as_coded` mode it is shifted by the window as the
/// authors' code does (windowed detectors start about `reach` bins beyond min_range); in
/// `paper` mode it selects the bins whose range lies in [min_range_m, max_range_m].
/// Either way the result is clamped so that the whole window stays inside the row (the
/// authors' code would read outside it instead).
struct range_gate {
  double min_range_m = 2.0;   ///< closest range tested
  double max_range_m = 80.0;  ///< farthest range tested

  /// Text parameters: `min_range`, `max_range` (m).
  [[nodiscard]] static parameter_table<range_gate> parameters() {
    return {real_parameter<range_gate>("min_range", "closest range tested (m)",
                                       &range_gate::min_range_m, metres_range),
            real_parameter<range_gate>("max_range", "farthest range tested (m)",
                                       &range_gate::max_range_m, metres_range)};
  }

  /// CUT bins for a row of `bin_count` bins whose windows reach `reach` bins either side.
  [[nodiscard]] bin_span columns(fidelity mode, double resolution, double range_offset,
                                 std::size_t bin_count, std::size_t reach) const noexcept {
    bin_span s =
        mode == fidelity::as_coded
            ? as_coded_columns(min_range_m, max_range_m, resolution, bin_count,
                               static_cast<double>(reach) + 1.0, static_cast<double>(reach))
            : range_columns(min_range_m, max_range_m, resolution, range_offset, bin_count);
    // Keep the window (and the as-coded running-sum start at first-1) inside the row.
    if (bin_count < 2 * reach + 2) return {0, 0};
    s.first = std::max(s.first, reach + 1);
    s.last = std::min(s.last, bin_count - reach);
    if (s.last < s.first) s.last = s.first;
    return s;
  }
};

}  // namespace radar_extract::cfar
