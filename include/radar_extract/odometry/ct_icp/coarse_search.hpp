// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include <radar_extract/odometry/ct_icp/association_settings.hpp>
#include <radar_extract/odometry/ct_icp/scan_preparation.hpp>
#include <radar_extract/odometry/ct_icp/window.hpp>
#include <radar_extract/odometry/se2_lie.hpp>
#include <radar_extract/odometry/voxel_submap.hpp>

namespace radar_extract::odometry::detail {

/// A coarse rigid overlap search (subsampled points, translations within
/// `initial_search_m`, headings within `initial_search_rad`) around knot k's pose; returns
/// the best motion relative to it. Used once, when no velocity is known yet.
[[nodiscard]] inline vec3<double> coarse_search(const prepared& prep, const knot& k0,
                                                const voxel_submap& map, double voxel_size_m,
                                                const association_settings& a,
                                                std::size_t min_points) {
  if (prep.q.size() < min_points || map.empty()) return vec3<double>::Zero();
  const std::size_t stride = std::max<std::size_t>(1, prep.q.size() / 150);
  const double step = 0.5 * voxel_size_m;
  const double near = 0.75 * voxel_size_m;
  const int nt = static_cast<int>(std::ceil(a.initial_search_m / step));
  const int nr = static_cast<int>(std::ceil(a.initial_search_rad / 0.01));
  vec3<double> best = vec3<double>::Zero();
  long best_score = -1;
  for (int ir = -nr; ir <= nr; ++ir) {
    const double th = k0.pose[2] + 0.01 * ir;
    const double c = std::cos(th), s = std::sin(th);
    for (int ix = -nt; ix <= nt; ++ix)
      for (int iy = -nt; iy <= nt; ++iy) {
        const double dx = step * ix, dy = step * iy;
        if (dx * dx + dy * dy > a.initial_search_m * a.initial_search_m) continue;
        long score = 0;
        for (std::size_t i = 0; i < prep.q.size(); i += stride) {
          const Eigen::Vector2d w(k0.pose[0] + dx + c * prep.q[i].x() - s * prep.q[i].y(),
                                  k0.pose[1] + dy + s * prep.q[i].x() + c * prep.q[i].y());
          if (map.nearest(w, near)) ++score;
        }
        // Ties go to the smaller motion.
        if (score > best_score ||
            (score == best_score && dx * dx + dy * dy < best.head<2>().squaredNorm())) {
          best_score = score;
          best = vec3<double>(dx, dy, 0.01 * ir);
        }
      }
  }
  const vec3<double> target(k0.pose[0] + best[0], k0.pose[1] + best[1], k0.pose[2] + best[2]);
  return se2_between<double>(k0.pose, target);
}

}  // namespace radar_extract::odometry::detail
