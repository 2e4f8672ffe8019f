// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <radar_extract/error.hpp>
#include <radar_extract/se2.hpp>
#include <radar_extract/stamped_pose.hpp>

namespace radar_extract::eval {

/// @brief Frame-to-frame (consecutive, delta = 1 frame) relative pose error statistics.
struct relative_pose_error {
  std::vector<double> translation_m;  ///< |t(E_i)| per pair, metres
  std::vector<double> rotation_rad;   ///< rotation angle of E_i per pair (|heading| in SE(2))
  double mean_translation_m = 0.0;
  double mean_rotation_rad = 0.0;
  double rms_translation_m = 0.0;
  double rms_rotation_rad = 0.0;
  double max_translation_m = 0.0;
  double max_rotation_rad = 0.0;

  /// Mean heading / rotation error in degrees.
  [[nodiscard]] double mean_rotation_deg() const noexcept {
    return mean_rotation_rad * 180.0 / 3.141592653589793;
  }
};

namespace detail {

inline void finish(relative_pose_error& r) {
  const std::size_t n = r.translation_m.size();
  if (n == 0) return;
  double st = 0, sr = 0, qt = 0, qr = 0;
  for (std::size_t i = 0; i < n; ++i) {
    st += r.translation_m[i];
    sr += r.rotation_rad[i];
    qt += r.translation_m[i] * r.translation_m[i];
    qr += r.rotation_rad[i] * r.rotation_rad[i];
    r.max_translation_m = std::max(r.max_translation_m, r.translation_m[i]);
    r.max_rotation_rad = std::max(r.max_rotation_rad, r.rotation_rad[i]);
  }
  const auto dn = static_cast<double>(n);
  r.mean_translation_m = st / dn;
  r.mean_rotation_rad = sr / dn;
  r.rms_translation_m = std::sqrt(qt / dn);
  r.rms_rotation_rad = std::sqrt(qr / dn);
}

inline void check_rpe_sizes(std::size_t g, std::size_t e) {
  if (g != e)
    throw input_error("eval::frame_to_frame_error", "ground truth has " + std::to_string(g) +
                                                        " poses but the estimate has " +
                                                        std::to_string(e));
}

}  // namespace detail

/// @brief Consecutive relative pose errors E_i = (G_i^-1 G_{i+1})^-1 (P_i^-1 P_{i+1}) of
/// planar poses (evo's RPE with delta = 1 frame, SE(2)): |t(E_i)| and |theta(E_i)|.
[[nodiscard]] inline relative_pose_error frame_to_frame_error(std::span<const se2> gt,
                                                              std::span<const se2> est) {
  detail::check_rpe_sizes(gt.size(), est.size());
  relative_pose_error r;
  for (std::size_t i = 0; i + 1 < gt.size(); ++i) {
    const se2 e = (gt[i].inverse() * gt[i + 1]).inverse() * (est[i].inverse() * est[i + 1]);
    r.translation_m.push_back(std::hypot(e.x, e.y));
    r.rotation_rad.push_back(std::abs(wrap_angle(e.theta)));
  }
  detail::finish(r);
  return r;
}

/// @brief Frame-to-frame errors of relative transforms given directly (for example
/// `T_k_{k+1}` from a ground-truth odometry file and from the estimator), pair by pair.
[[nodiscard]] inline relative_pose_error relative_transform_error(std::span<const se2> gt_deltas,
                                                                  std::span<const se2> est_deltas) {
  detail::check_rpe_sizes(gt_deltas.size(), est_deltas.size());
  relative_pose_error r;
  for (std::size_t i = 0; i < gt_deltas.size(); ++i) {
    const se2 e = gt_deltas[i].inverse() * est_deltas[i];
    r.translation_m.push_back(std::hypot(e.x, e.y));
    r.rotation_rad.push_back(std::abs(wrap_angle(e.theta)));
  }
  detail::finish(r);
  return r;
}

/// @brief Consecutive relative pose errors of SE(3) trajectories (one to one): |t(E_i)| and
/// the rotation angle of E_i.
[[nodiscard]] inline relative_pose_error frame_to_frame_error(const trajectory& gt,
                                                              const trajectory& est) {
  detail::check_rpe_sizes(gt.size(), est.size());
  relative_pose_error r;
  for (std::size_t i = 0; i + 1 < gt.size(); ++i) {
    const Eigen::Isometry3d e = (gt[i].pose.inverse() * gt[i + 1].pose).inverse() *
                                (est[i].pose.inverse() * est[i + 1].pose);
    r.translation_m.push_back(e.translation().norm());
    r.rotation_rad.push_back(Eigen::AngleAxisd(e.linear()).angle());
  }
  detail::finish(r);
  return r;
}

}  // namespace radar_extract::eval
