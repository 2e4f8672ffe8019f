// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace radar_extract::sim {

/// @brief A Manhattan street grid: streets run along x at each `ys[j]` and along y at each
/// `xs[i]`, between the first and last crossing. Intersection (i, j) is at (xs[i], ys[j]).
/// `half_width_x[i]` is the facade-to-centre half width of the street at x = xs[i].
struct road_network {
  std::vector<double> xs;
  std::vector<double> ys;
  std::vector<double> half_width_x;  ///< per street at xs[i]
  std::vector<double> half_width_y;  ///< per street at ys[j]
  double lane_offset_m = 2.0;        ///< vehicles drive this far right of the centre line
  std::size_t drivable_margin = 0;   ///< outermost streets on each side a drive avoids

  /// True if intersection (i, j) may be driven through.
  [[nodiscard]] bool drivable(long i, long j) const noexcept {
    const auto m = static_cast<long>(drivable_margin);
    return i >= m && j >= m && i < static_cast<long>(xs.size()) - m &&
           j < static_cast<long>(ys.size()) - m;
  }

  [[nodiscard]] Eigen::Vector2d node(std::size_t i, std::size_t j) const noexcept {
    return {xs[i], ys[j]};
  }
  [[nodiscard]] bool empty() const noexcept {
    return xs.size() < 2 + 2 * drivable_margin || ys.size() < 2 + 2 * drivable_margin;
  }
};

}  // namespace radar_extract::sim
