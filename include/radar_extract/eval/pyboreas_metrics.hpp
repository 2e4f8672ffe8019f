// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/detail/se3_log.hpp>
#include <radar_extract/eval/kitti_metrics.hpp>
#include <radar_extract/se2.hpp>

namespace radar_extract::eval {

/// Which pyboreas benchmark: radar (SE(2)) or lidar/camera (SE(3)).
enum class pyboreas_dimension { planar = 2, spatial = 3 };

/// @brief Parameters of pyboreas' `calc_sequence_errors` (utiasASRL/pyboreas
/// `pyboreas/utils/odometry.py`).
struct pyboreas_options {
  pyboreas_dimension dimension = pyboreas_dimension::planar;
  /// First-frame step; 0 picks pyboreas' choice: 4 for planar (4 Hz radar), 10 for spatial.
  std::size_t step_frames = 0;
  std::vector<double> lengths_m{100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0};
};

/// @brief KITTI-style errors the pyboreas way, on poses `T_world_k` (sensor -> world, one to
/// one with the ground truth; pyboreas' files hold the inverse `T_k_world`).
///
/// Differences from the devkit (`kitti_errors`): double arithmetic; rigid inverses by
/// transposition; E = dG dE^-1 with dG = T_gt[last] T_gt[first]^-1 in the `T_k_world`
/// convention (the inverse of the devkit's E: same angle and translation norm); for planar
/// evaluation E goes through the SE(3) log, its z, roll and pitch are zeroed and it comes back
/// through exp; step 4 (planar) or 10 (spatial). The speed column keeps pyboreas' 0.1 s frame
/// period. Aggregate sequences with `mean_of_sequences` (pyboreas), not `pool` (devkit).
[[nodiscard]] inline kitti_result pyboreas_errors(std::span<const Eigen::Matrix4d> gt,
                                                  std::span<const Eigen::Matrix4d> est,
                                                  const pyboreas_options& options = {}) {
  kitti_options ko;
  ko.lengths_m = options.lengths_m;
  ko.step_frames = options.step_frames != 0
                       ? options.step_frames
                       : (options.dimension == pyboreas_dimension::planar ? 4U : 10U);
  ko.arithmetic = kitti_arithmetic::double_precision;
  detail::check_options(ko, "eval::pyboreas_errors: options");
  detail::check_poses(gt, est, "eval::pyboreas_errors");
  const auto arithmetic = kitti_arithmetic::double_precision;
  kitti_result result;
  const std::vector<double> dist = detail::trajectory_distances(gt, arithmetic);
  std::vector<Eigen::Matrix4d> gt_vi(gt.size()), est_vi(est.size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    gt_vi[i] = detail::rigid_inverse(gt[i]);
    est_vi[i] = detail::rigid_inverse(est[i]);
  }
  for (std::size_t first = 0; first < gt.size(); first += ko.step_frames) {
    for (const double length : ko.lengths_m) {
      const std::size_t last =
          detail::last_frame_from_segment_length(dist, first, length, arithmetic);
      if (last == dist.size()) continue;
      const Eigen::Matrix4d delta_gt = gt_vi[last] * detail::rigid_inverse(gt_vi[first]);
      const Eigen::Matrix4d delta_est = est_vi[last] * detail::rigid_inverse(est_vi[first]);
      Eigen::Matrix4d e = delta_gt * detail::rigid_inverse(delta_est);
      if (options.dimension == pyboreas_dimension::planar) {
        Eigen::Matrix<double, 6, 1> xi = detail::se3_log(e);
        xi(2) = xi(3) = xi(4) = 0.0;  // z, roll, pitch
        e = detail::se3_exp(xi);
      }
      segment_error s;
      s.first_frame = first;
      s.last_frame = last;
      s.length_m = length;
      s.rotation_per_m = detail::rotation_error(e, arithmetic) / length;
      s.translation_per_m = detail::translation_error(e, arithmetic) / length;
      s.speed_mps = length / (0.1 * static_cast<double>(last - first + 1));
      result.segments.push_back(s);
    }
  }
  detail::compute_means(result, arithmetic);
  return result;
}

/// pyboreas errors of two one-to-one trajectories (`T_world_k`).
[[nodiscard]] inline kitti_result pyboreas_errors(const trajectory& gt, const trajectory& est,
                                                  const pyboreas_options& options = {}) {
  std::vector<Eigen::Matrix4d> g(gt.size()), e(est.size());
  for (std::size_t i = 0; i < gt.size(); ++i) g[i] = gt[i].pose.matrix();
  for (std::size_t i = 0; i < est.size(); ++i) e[i] = est[i].pose.matrix();
  return pyboreas_errors(std::span<const Eigen::Matrix4d>(g), std::span<const Eigen::Matrix4d>(e),
                         options);
}

/// @brief pyboreas' aggregate (`compute_kitti_metrics`): the mean over sequences of each
/// sequence's mean, not the devkit's pooled mean. The returned segments are all of them.
[[nodiscard]] inline kitti_result mean_of_sequences(std::span<const kitti_result> sequences) {
  kitti_result all;
  std::size_t n = 0;
  for (const auto& s : sequences) {
    all.segments.insert(all.segments.end(), s.segments.begin(), s.segments.end());
    if (s.empty()) continue;  // pyboreas would divide by zero here; we skip the sequence
    all.translation_error += s.translation_error;
    all.rotation_error += s.rotation_error;
    ++n;
  }
  if (n > 0) {
    all.translation_error /= static_cast<double>(n);
    all.rotation_error /= static_cast<double>(n);
  }
  return all;
}

}  // namespace radar_extract::eval
