// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>

namespace radar_extract::odometry {

/// The costs over one window's two knots take four parameter blocks of 3 (pose_k, vel_k,
/// pose_k1, vel_k1).
inline constexpr std::size_t knot_blocks = 4;

/// True when Ceres asks for the Jacobian of at least one of the four blocks.
[[nodiscard]] inline bool wants_knot_jacobians(double** jacobians) noexcept {
  if (jacobians == nullptr) return false;
  for (std::size_t b = 0; b < knot_blocks; ++b)
    if (jacobians[b] != nullptr) return true;
  return false;
}

/// Calls `fill(b, jacobians[b])` for each block b whose Jacobian Ceres asks for (row-major,
/// 3 columns).
template <class Fill>
void for_each_knot_jacobian(double** jacobians, Fill&& fill) {
  for (std::size_t b = 0; b < knot_blocks; ++b)
    if (jacobians[b] != nullptr) fill(b, jacobians[b]);
}

}  // namespace radar_extract::odometry
