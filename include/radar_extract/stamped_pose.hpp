// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include <radar_extract/se2.hpp>

namespace radar_extract {

/// @brief A pose (SE(3), `T_world_sensor` unless a reader says otherwise) at a time.
struct stamped_pose {
  std::int64_t timestamp_us = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();

  [[nodiscard]] se2 planar() const noexcept { return se2::from_se3(pose); }
};

/// A trajectory: poses in time order.
using trajectory = std::vector<stamped_pose>;

}  // namespace radar_extract
