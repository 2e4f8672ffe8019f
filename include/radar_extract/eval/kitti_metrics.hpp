// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/planar_projection.hpp>
#include <radar_extract/se2.hpp>
#include <radar_extract/stamped_pose.hpp>

namespace radar_extract::eval {

/// @brief One evaluated segment, as a row of the KITTI devkit's `errors/<seq>.txt`.
struct segment_error {
  std::size_t first_frame = 0;     ///< index of the segment's first pose
  std::size_t last_frame = 0;      ///< first index whose path distance exceeds the length
  double rotation_per_m = 0.0;     ///< rotation error angle / length, rad/m
  double translation_per_m = 0.0;  ///< translation error norm / length (a ratio)
  double length_m = 0.0;           ///< nominal segment length (not the travelled one)
  double speed_mps = 0.0;          ///< length / (frame_period * frame count): plots only
};

/// Arithmetic of the KITTI procedure.
enum class kitti_arithmetic {
  devkit_float,     ///< bit-for-bit the devkit's mix: float distances and errors, double matrices
  double_precision  ///< everything in double (KISS-ICP's port, pyboreas)
};

/// @brief Parameters of the KITTI odometry procedure (defaults = `evaluate_odometry.cpp`).
struct kitti_options {
  std::vector<double> lengths_m{100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0};
  std::size_t step_frames = 10;  ///< first frames 0, step, 2*step, ...
  double frame_period_s = 0.1;   ///< used only for the speed column (KITTI: 10 Hz)
  kitti_arithmetic arithmetic = kitti_arithmetic::devkit_float;
};

/// @brief The segments of one or more sequences and their plain (pooled) means.
struct kitti_result {
  std::vector<segment_error> segments;
  double translation_error = 0.0;  ///< mean of t_err/L over all segments (a ratio; x100 = %)
  double rotation_error = 0.0;     ///< mean of r_err/L over all segments, rad/m

  /// Translational drift in percent (the paper's ATE column).
  [[nodiscard]] double translation_percent() const noexcept { return 100.0 * translation_error; }
  /// Rotational drift in deg/m (the paper's ARE column is this x1000).
  [[nodiscard]] double rotation_deg_per_m() const noexcept {
    return rotation_error * 180.0 / std::numbers::pi;
  }
  /// True when no segment was long enough (trajectory shorter than the shortest length).
  [[nodiscard]] bool empty() const noexcept { return segments.empty(); }
};

/// @brief Mean errors of the segments of one length or one speed bin.
struct error_bin {
  double key = 0.0;                ///< the length (m) or the speed bin centre (m/s)
  double translation_error = 0.0;  ///< mean t_err/L (ratio)
  double rotation_error = 0.0;     ///< mean r_err/L (rad/m)
  std::size_t count = 0;           ///< segments in the bin
};

namespace detail {

/// Cumulative GT path length, as the devkit's `trajectoryDistances`.
[[nodiscard]] inline std::vector<double> trajectory_distances(
    std::span<const Eigen::Matrix4d> poses, kitti_arithmetic arithmetic) {
  std::vector<double> dist;
  dist.reserve(poses.size());
  if (poses.empty()) return dist;
  dist.push_back(0.0);
  float acc = 0.0F;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const Eigen::Vector3d d = poses[i - 1].block<3, 1>(0, 3) - poses[i].block<3, 1>(0, 3);
    if (arithmetic == kitti_arithmetic::devkit_float) {
      const auto dx = static_cast<float>(d.x()), dy = static_cast<float>(d.y()),
                 dz = static_cast<float>(d.z());
      acc = acc + std::sqrt(dx * dx + dy * dy + dz * dz);
      dist.push_back(static_cast<double>(acc));
    } else {
      dist.push_back(dist.back() + d.norm());
    }
  }
  return dist;
}

/// First index i >= first with dist[i] > dist[first] + length, or dist.size() if none.
[[nodiscard]] inline std::size_t last_frame_from_segment_length(const std::vector<double>& dist,
                                                                std::size_t first, double length,
                                                                kitti_arithmetic arithmetic) {
  const double target =
      arithmetic == kitti_arithmetic::devkit_float
          ? static_cast<double>(static_cast<float>(dist[first]) + static_cast<float>(length))
          : dist[first] + length;
  for (std::size_t i = first; i < dist.size(); ++i)
    if (dist[i] > target) return i;
  return dist.size();
}

/// Rotation angle of the error transform by the trace formula (clamped acos).
[[nodiscard]] inline double rotation_error(const Eigen::Matrix4d& e, kitti_arithmetic arithmetic) {
  if (arithmetic == kitti_arithmetic::devkit_float) {
    const auto a = static_cast<float>(e(0, 0)), b = static_cast<float>(e(1, 1)),
               c = static_cast<float>(e(2, 2));
    // The devkit: `float d = 0.5*(a+b+c-1.0)`: float sum, double scale, float result.
    const auto d = static_cast<float>(0.5 * (static_cast<double>(a + b + c) - 1.0));
    return static_cast<double>(std::acos(std::max(std::min(d, 1.0F), -1.0F)));
  }
  const double d = 0.5 * (e(0, 0) + e(1, 1) + e(2, 2) - 1.0);
  return std::acos(std::max(std::min(d, 1.0), -1.0));
}

/// Translation norm of the error transform.
[[nodiscard]] inline double translation_error(const Eigen::Matrix4d& e,
                                              kitti_arithmetic arithmetic) {
  if (arithmetic == kitti_arithmetic::devkit_float) {
    const auto dx = static_cast<float>(e(0, 3)), dy = static_cast<float>(e(1, 3)),
               dz = static_cast<float>(e(2, 3));
    return static_cast<double>(std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return e.block<3, 1>(0, 3).norm();
}

/// Mean of t and r over segments; float accumulation in devkit mode (as its `saveStats`).
inline void compute_means(kitti_result& r, kitti_arithmetic arithmetic) {
  if (r.segments.empty()) {
    r.translation_error = r.rotation_error = 0.0;
    return;
  }
  if (arithmetic == kitti_arithmetic::devkit_float) {
    float t = 0.0F, q = 0.0F;
    for (const auto& s : r.segments) {
      t += static_cast<float>(s.translation_per_m);
      q += static_cast<float>(s.rotation_per_m);
    }
    const auto n = static_cast<float>(r.segments.size());
    r.translation_error = static_cast<double>(t / n);
    r.rotation_error = static_cast<double>(q / n);
    return;
  }
  double t = 0.0, q = 0.0;
  for (const auto& s : r.segments) {
    t += s.translation_per_m;
    q += s.rotation_per_m;
  }
  const auto n = static_cast<double>(r.segments.size());
  r.translation_error = t / n;
  r.rotation_error = q / n;
}

inline void check_options(const kitti_options& options, const char* where) {
  if (options.step_frames == 0) throw input_error(where, "step_frames must be at least 1");
  if (options.lengths_m.empty()) throw input_error(where, "lengths_m is empty");
  for (const double l : options.lengths_m)
    if (!(l > 0.0) || !std::isfinite(l))
      throw input_error(where, "every segment length must be positive and finite");
  if (!(options.frame_period_s > 0.0)) throw input_error(where, "frame_period_s must be positive");
}

inline void check_poses(std::span<const Eigen::Matrix4d> gt, std::span<const Eigen::Matrix4d> est,
                        const char* where) {
  if (gt.size() != est.size())
    throw input_error(where, "ground truth has " + std::to_string(gt.size()) +
                                 " poses but the estimate has " + std::to_string(est.size()) +
                                 " (they must correspond one to one)");
  for (std::size_t i = 0; i < gt.size(); ++i)
    if (!gt[i].allFinite() || !est[i].allFinite())
      throw input_error(where, "pose " + std::to_string(i) + " is not finite");
}

/// Mean errors of the segments selected by `in_bin`; nothing when `count <= min_count`.
template <class InBin>
[[nodiscard]] std::optional<error_bin> mean_segment_error(const kitti_result& result, double key,
                                                          double min_count, InBin in_bin) {
  error_bin b;
  b.key = key;
  for (const auto& s : result.segments)
    if (in_bin(s)) {
      b.translation_error += s.translation_per_m;
      b.rotation_error += s.rotation_per_m;
      ++b.count;
    }
  if (!(static_cast<double>(b.count) > min_count)) return std::nullopt;
  b.translation_error /= static_cast<double>(b.count);
  b.rotation_error /= static_cast<double>(b.count);
  return b;
}

}  // namespace detail

/// @brief The KITTI odometry devkit procedure (`evaluate_odometry.cpp`, `calcSequenceErrors`)
/// on poses `T_world_k` (4x4, sensor -> world; ground truth and estimate one to one).
///
/// Segment distances come from the ground truth; for each first frame 0, step, 2 step, ... and
/// each length L the last frame is the first whose distance exceeds dist[first] + L;
/// E = (E_first^-1 E_last)^-1 (G_first^-1 G_last); r_err = acos((tr R_E - 1)/2), t_err = |t_E|;
/// both divided by the nominal L. The means pool every segment. Inverses are general 4x4
/// inverses, as the devkit's `Matrix::inv`.
[[nodiscard]] inline kitti_result kitti_errors(std::span<const Eigen::Matrix4d> gt,
                                               std::span<const Eigen::Matrix4d> est,
                                               const kitti_options& options = {}) {
  detail::check_options(options, "eval::kitti_errors: options");
  detail::check_poses(gt, est, "eval::kitti_errors");
  kitti_result result;
  const auto arithmetic = options.arithmetic;
  const std::vector<double> dist = detail::trajectory_distances(gt, arithmetic);
  for (std::size_t first = 0; first < gt.size(); first += options.step_frames) {
    const Eigen::Matrix4d gt_first_inv = gt[first].inverse();
    const Eigen::Matrix4d est_first_inv = est[first].inverse();
    for (const double length : options.lengths_m) {
      const std::size_t last =
          detail::last_frame_from_segment_length(dist, first, length, arithmetic);
      if (last == dist.size()) continue;
      const Eigen::Matrix4d delta_gt = gt_first_inv * gt[last];
      const Eigen::Matrix4d delta_est = est_first_inv * est[last];
      const Eigen::Matrix4d e = delta_est.inverse() * delta_gt;
      const double r = detail::rotation_error(e, arithmetic);
      const double t = detail::translation_error(e, arithmetic);
      const double frames = static_cast<double>(last - first + 1);
      segment_error s;
      s.first_frame = first;
      s.last_frame = last;
      s.length_m = length;
      if (arithmetic == kitti_arithmetic::devkit_float) {
        const auto len = static_cast<float>(length);
        s.rotation_per_m = static_cast<double>(static_cast<float>(r) / len);
        s.translation_per_m = static_cast<double>(static_cast<float>(t) / len);
        s.speed_mps = static_cast<double>(static_cast<float>(
            static_cast<double>(len) /
            (options.frame_period_s * static_cast<double>(static_cast<float>(frames)))));
      } else {
        s.rotation_per_m = r / length;
        s.translation_per_m = t / length;
        s.speed_mps = length / (options.frame_period_s * frames);
      }
      result.segments.push_back(s);
    }
  }
  detail::compute_means(result, arithmetic);
  return result;
}

/// KITTI errors of `T_world_k` isometries.
[[nodiscard]] inline kitti_result kitti_errors(std::span<const Eigen::Isometry3d> gt,
                                               std::span<const Eigen::Isometry3d> est,
                                               const kitti_options& options = {}) {
  std::vector<Eigen::Matrix4d> g(gt.size()), e(est.size());
  for (std::size_t i = 0; i < gt.size(); ++i) g[i] = gt[i].matrix();
  for (std::size_t i = 0; i < est.size(); ++i) e[i] = est[i].matrix();
  return kitti_errors(std::span<const Eigen::Matrix4d>(g), std::span<const Eigen::Matrix4d>(e),
                      options);
}

/// KITTI errors of two trajectories whose poses correspond one to one (timestamps are not
/// used; align them first, e.g. with `eval::associate`).
[[nodiscard]] inline kitti_result kitti_errors(const trajectory& gt, const trajectory& est,
                                               const kitti_options& options = {}) {
  std::vector<Eigen::Matrix4d> g(gt.size()), e(est.size());
  for (std::size_t i = 0; i < gt.size(); ++i) g[i] = gt[i].pose.matrix();
  for (std::size_t i = 0; i < est.size(); ++i) e[i] = est[i].pose.matrix();
  return kitti_errors(std::span<const Eigen::Matrix4d>(g), std::span<const Eigen::Matrix4d>(e),
                      options);
}

/// @brief The SE(2) variant: planar poses embedded in SE(3) (z = 0, rotation about z), so the
/// rotation error is |heading error| and the translation error its planar norm.
[[nodiscard]] inline kitti_result kitti_errors(std::span<const se2> gt, std::span<const se2> est,
                                               const kitti_options& options = {}) {
  std::vector<Eigen::Matrix4d> g(gt.size()), e(est.size());
  for (std::size_t i = 0; i < gt.size(); ++i) g[i] = gt[i].to_se3().matrix();
  for (std::size_t i = 0; i < est.size(); ++i) e[i] = est[i].to_se3().matrix();
  return kitti_errors(std::span<const Eigen::Matrix4d>(g), std::span<const Eigen::Matrix4d>(e),
                      options);
}

/// @brief The planar KITTI evaluation of 3D poses: both trajectories projected by
/// `planar_trajectory` (each relative to its own first pose, onto the plane normal to body
/// axis `normal`; automatic decides from the ground truth, see `plane_normal`), then the SE(2)
/// procedure. Right for z-up and z-down (Boreas radar) sensor frames and for KITTI's y-down
/// camera alike, where a projection of the absolute poses onto the world x-y plane is not.
[[nodiscard]] inline kitti_result kitti_errors_planar(
    const trajectory& gt, const trajectory& est, const kitti_options& options = {},
    plane_normal normal = plane_normal::automatic) {
  const plane_normal n = resolve_plane_normal(normal, gt);
  const std::vector<se2> g = planar_trajectory(gt, n), e = planar_trajectory(est, n);
  return kitti_errors(std::span<const se2>(g), std::span<const se2>(e), options);
}

/// @brief Pools the segments of several sequences (the devkit's overall `stats.txt`: a plain
/// mean over every segment of every sequence, not a mean of sequence means).
[[nodiscard]] inline kitti_result pool(
    std::span<const kitti_result> sequences,
    kitti_arithmetic arithmetic = kitti_arithmetic::double_precision) {
  kitti_result all;
  for (const auto& s : sequences)
    all.segments.insert(all.segments.end(), s.segments.begin(), s.segments.end());
  detail::compute_means(all, arithmetic);
  return all;
}

/// @brief Mean errors per segment length (the devkit's `tl`/`rl` plot data). Lengths with
/// `count <= min_count` are left out (the devkit: more than 2.5 segments).
[[nodiscard]] inline std::vector<error_bin> errors_by_length(const kitti_result& result,
                                                             std::span<const double> lengths_m,
                                                             double min_count = 2.5) {
  std::vector<error_bin> bins;
  for (const double length : lengths_m)
    if (auto b = detail::mean_segment_error(result, length, min_count, [&](const segment_error& s) {
          return std::abs(s.length_m - length) < 1.0;
        }))
      bins.push_back(*b);
  return bins;
}

/// Mean errors per segment length for the default KITTI lengths 100..800 m.
[[nodiscard]] inline std::vector<error_bin> errors_by_length(const kitti_result& result) {
  const kitti_options defaults;
  return errors_by_length(result, defaults.lengths_m);
}

/// @brief Mean errors per speed (the devkit's `ts`/`rs` plot data): bins 2, 4, ..., 24 m/s,
/// each holding the segments within +-2 m/s (so bins overlap), kept when count > min_count.
[[nodiscard]] inline std::vector<error_bin> errors_by_speed(const kitti_result& result,
                                                            double min_count = 2.5) {
  std::vector<error_bin> bins;
  for (int k = 1; k <= 12; ++k) {
    const double speed = 2.0 * k;
    if (auto b = detail::mean_segment_error(result, speed, min_count, [&](const segment_error& s) {
          return std::abs(s.speed_mps - speed) < 2.0;
        }))
      bins.push_back(*b);
  }
  return bins;
}

}  // namespace radar_extract::eval
