// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include <radar_extract/error.hpp>
#include <radar_extract/se2.hpp>
#include <radar_extract/stamped_pose.hpp>

namespace radar_extract::eval {

/// @brief The body axis normal to the plane a trajectory moves in.
///
/// `automatic` decides from the ground truth: the axis the sensor mostly moves along is its
/// forward axis; forward x (radar, vehicle frames, either z-up or z-down) gives normal z,
/// forward z (a KITTI camera: x right, y down, z forward) gives normal y.
enum class plane_normal { automatic, x, y, z };

/// "x", "y", "z" or "auto".
[[nodiscard]] inline plane_normal parse_plane_normal(std::string_view s, const char* where) {
  if (s == "auto") return plane_normal::automatic;
  if (s == "x") return plane_normal::x;
  if (s == "y") return plane_normal::y;
  if (s == "z") return plane_normal::z;
  throw input_error(where, "'" + std::string(s) + "' is not a plane normal (auto, x, y, z)");
}

/// The name of a plane normal ("x", "y", "z", "auto").
[[nodiscard]] inline const char* to_string(plane_normal n) noexcept {
  switch (n) {
    case plane_normal::x:
      return "x";
    case plane_normal::y:
      return "y";
    case plane_normal::z:
      return "z";
    case plane_normal::automatic:
      break;
  }
  return "auto";
}

/// @brief The forward-axis rule of `plane_normal::automatic` on `t`: the body axis with the
/// largest summed step displacement (each step `T_{i-1}^-1 T_i` in the body frame) is
/// forward; forward z gives y, anything else z (also a trajectory that does not move).
[[nodiscard]] inline plane_normal detect_plane_normal(const trajectory& t) {
  std::array<double, 3> along{0.0, 0.0, 0.0};
  for (std::size_t i = 1; i < t.size(); ++i) {
    const Eigen::Vector3d step = (t[i - 1].pose.inverse() * t[i].pose).translation();
    for (int a = 0; a < 3; ++a) along[static_cast<std::size_t>(a)] += std::abs(step[a]);
  }
  const bool forward_z = along[2] > along[0] && along[2] > along[1];
  return forward_z ? plane_normal::y : plane_normal::z;
}

namespace detail {

/// A proper rotation P taking body axis `n` to z (a cyclic permutation of the axes).
[[nodiscard]] inline Eigen::Matrix3d axis_to_z(plane_normal n) noexcept {
  Eigen::Matrix3d p = Eigen::Matrix3d::Identity();
  if (n == plane_normal::y)
    p << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // x -> y, y -> z, z -> x
  else if (n == plane_normal::x)
    p << 0, 1, 0, 0, 0, 1, 1, 0, 0;  // x -> z, y -> x, z -> y
  return p;
}

}  // namespace detail

/// @brief The SE(2) trajectory of `t` in the plane normal to body axis `n` (not automatic):
/// each pose relative to the first (`T_0^-1 T_i`, the world becomes the first body frame),
/// the axes permuted so that `n` is z (`P T P^T`), then projected exactly
/// (`se2::from_se3`: drops the out-of-plane translation, roll and pitch).
///
/// Why relative to the first pose: a world-frame projection of a z-down sensor (Boreas'
/// radar, roll = pi) or of a y-down camera (KITTI) mirrors or loses the body frame, so it no
/// longer matches an odometry estimate that lives in the first body frame. The KITTI errors
/// of the full 3D poses are exactly invariant to both steps (a left multiplication and a
/// conjugation by a rotation), so only the projection itself changes them.
[[nodiscard]] inline std::vector<se2> planar_trajectory(const trajectory& t, plane_normal n) {
  if (n == plane_normal::automatic)
    throw input_error("eval::planar_trajectory", "pass a resolved plane normal (x, y or z)");
  std::vector<se2> out;
  out.reserve(t.size());
  if (t.empty()) return out;
  const Eigen::Isometry3d first_inv = t.front().pose.inverse();
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = detail::axis_to_z(n);
  const Eigen::Isometry3d p_inv = p.inverse();
  for (const auto& s : t) out.push_back(se2::from_se3(p * (first_inv * s.pose) * p_inv));
  return out;
}

/// The resolved normal: `n` itself, or detect_plane_normal(reference) for automatic.
[[nodiscard]] inline plane_normal resolve_plane_normal(plane_normal n,
                                                       const trajectory& reference) {
  return n == plane_normal::automatic ? detect_plane_normal(reference) : n;
}

}  // namespace radar_extract::eval
