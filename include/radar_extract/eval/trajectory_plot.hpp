// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <radar_extract/eval/svg_plot.hpp>
#include <radar_extract/stamped_pose.hpp>

namespace radar_extract::eval {

/// @brief `est` re-expressed so its first pose coincides with `gt`'s first pose
/// (est'_k = G_0 E_0^-1 E_k): odometry starts at the identity, ground truth in a map frame.
[[nodiscard]] inline trajectory align_to_first(const trajectory& gt, const trajectory& est) {
  if (gt.empty() || est.empty()) return est;
  const Eigen::Isometry3d a = gt.front().pose * est.front().pose.inverse();
  trajectory out = est;
  for (auto& p : out) p.pose = a * p.pose;
  return out;
}

/// The x-y path of a trajectory as a plot series.
[[nodiscard]] inline plot_series xy_series(const trajectory& t, std::string label,
                                           std::string colour = {}) {
  plot_series s;
  s.label = std::move(label);
  s.colour = std::move(colour);
  s.x.reserve(t.size());
  s.y.reserve(t.size());
  for (const auto& p : t) {
    s.x.push_back(p.pose.translation().x());
    s.y.push_back(p.pose.translation().y());
  }
  return s;
}

/// @brief Equal-aspect x-y plot of estimates over the ground truth (dashed black), each
/// estimate aligned to the ground truth's first pose. Save it with `.save(file)`.
[[nodiscard]] inline line_plot trajectory_plot(
    const trajectory& gt, const std::vector<std::pair<std::string, trajectory>>& estimates,
    std::string title = {}) {
  line_plot p;
  p.title(std::move(title)).x_label("x [m]").y_label("y [m]").equal_aspect().size(640, 640);
  plot_series g = xy_series(gt, "ground truth", "#000000");
  g.dash = "6 3";
  p.add(std::move(g));
  for (std::size_t i = 0; i < estimates.size(); ++i)
    p.add(
        xy_series(align_to_first(gt, estimates[i].second), estimates[i].first, detail::palette(i)));
  return p;
}

}  // namespace radar_extract::eval
