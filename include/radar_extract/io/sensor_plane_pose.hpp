// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Geometry>

#include <radar_extract/se2.hpp>

namespace radar_extract::io {

/// @brief The SE(2) pose of a ground-truth pose `T_world_sensor` whose sensor z axis is
/// vertical, in the sense of the sensor's own plane: for a z-up sensor `se2::from_se3(T)`;
/// for a z-down one (Boreas' radar, roll = pi) the same after flipping the world about its x
/// axis (`F T`, F = diag(1, -1, -1)), that is (x, -y, -heading).
///
/// Why: odometry estimates rotate about the sensor's z axis. `se2::from_se3` of a z-down pose
/// keeps the world's y-left convention and so mirrors every body-frame motion (lateral
/// offsets and turns change sign); the flip keeps `a^-1 b` equal to the sensor's motion.
[[nodiscard]] inline se2 sensor_plane_pose(const Eigen::Isometry3d& t_world_sensor) noexcept {
  if (t_world_sensor.linear()(2, 2) >= 0.0) return se2::from_se3(t_world_sensor);
  Eigen::Isometry3d flip = Eigen::Isometry3d::Identity();
  flip.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return se2::from_se3(flip * t_world_sensor);
}

}  // namespace radar_extract::io
