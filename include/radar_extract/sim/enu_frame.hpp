// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Geometry>

#include <radar_extract/se2.hpp>
#include <radar_extract/sim/trajectory.hpp>

namespace radar_extract::sim {

/// @brief The simulator's planar world shares the z-down radar-frame convention
/// (x = r cos a, y = r sin a). Boreas pose files hold `T_enu_sensor` with a z-up ENU world
/// and a z-down radar (roll near pi). This maps a simulated pose to that form:
/// `T_enu_sensor = Rx(pi) * T_world_sensor`, so ENU = (x, -y, -z) of the simulator world.
/// Relative motion between two poses is unchanged by the flip.
[[nodiscard]] inline Eigen::Isometry3d to_enu_pose(const se2& world_sensor) {
  Eigen::Isometry3d flip = Eigen::Isometry3d::Identity();
  flip.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return flip * world_sensor.to_se3();
}

/// Velocity in ENU (east, north) of a vehicle at `pose` moving with `v` (see to_enu_pose).
[[nodiscard]] inline Eigen::Vector2d to_enu_velocity(const se2& pose, const body_velocity& v) {
  return {v.forward_mps * std::cos(pose.theta), -v.forward_mps * std::sin(pose.theta)};
}

}  // namespace radar_extract::sim
