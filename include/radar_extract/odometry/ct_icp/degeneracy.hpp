// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <radar_extract/odometry/ct_icp/fallback_settings.hpp>
#include <radar_extract/odometry/ct_icp/window.hpp>
#include <radar_extract/odometry/scan_result.hpp>
#include <radar_extract/odometry/se2_lie.hpp>
#include <radar_extract/odometry/voxel_submap.hpp>

namespace radar_extract::odometry::detail {

/// Point-to-point ICP slides along a corridor; the structure's normals show it. The
/// unobserved direction is taken from the motion prior instead.
inline void check_degeneracy(const std::vector<Eigen::Vector2d>& matched_map,
                             const vec3<double>& pred_pose, const vec3<double>& pred_vel,
                             const voxel_submap& map, const fallback_settings& f, window& w) {
  Eigen::Matrix2d info = Eigen::Matrix2d::Zero();
  std::size_t normals = 0, examined = 0;
  // A subsample is enough to see the structure.
  const std::size_t stride = std::max<std::size_t>(1, matched_map.size() / 400);
  for (std::size_t i = 0; i < matched_map.size(); i += stride) {
    ++examined;
    const auto nrm = map.local_normal(matched_map[i]);
    if (!nrm) continue;
    info += *nrm * nrm->transpose();
    ++normals;
  }
  // Scattered points (no lines) constrain every direction; only line-dominated scenes count.
  if (normals < 10 || static_cast<double>(normals) < 0.5 * static_cast<double>(examined)) return;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(info);
  if (!(eig.eigenvalues()[0] < f.degeneracy_ratio * eig.eigenvalues()[1])) return;
  const Eigen::Vector2d weak = eig.eigenvectors().col(0);
  const Eigen::Vector2d d = w.pose1.head<2>() - pred_pose.head<2>();
  w.pose1.head<2>() -= d.dot(weak) * weak;
  if (f.degenerate_hold_heading) {
    w.pose1[2] = pred_pose[2];
    w.vel0[2] = pred_vel[2];
    w.vel1[2] = pred_vel[2];
  }
  // The same direction in the body frame for the twists.
  const double c = std::cos(w.pose1[2]), s = std::sin(w.pose1[2]);
  const Eigen::Vector2d weak_body(c * weak.x() + s * weak.y(), -s * weak.x() + c * weak.y());
  for (vec3<double>* v : {&w.vel0, &w.vel1}) {
    const Eigen::Vector2d dv = v->head<2>() - pred_vel.head<2>();
    v->head<2>() -= dv.dot(weak_body) * weak_body;
  }
  // Inner knots were solved with the unobserved direction free: the corrected ends alone
  // carry the trajectory.
  w.inner.clear();
  w.status = w.status | scan_status::degenerate;
}

}  // namespace radar_extract::odometry::detail
