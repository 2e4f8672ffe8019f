// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace radar_extract::eval::detail {

/// Skew-symmetric matrix of a 3-vector.
[[nodiscard]] inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// SE(3) log as in lgmath/pylgmath `tran2vec`: xi = [rho; phi], t = J(phi) rho.
[[nodiscard]] inline Eigen::Matrix<double, 6, 1> se3_log(const Eigen::Matrix4d& t) {
  const Eigen::Matrix3d r = t.block<3, 3>(0, 0);
  const Eigen::AngleAxisd aa(r);
  const Eigen::Vector3d phi = aa.axis() * aa.angle();
  const double theta = aa.angle();
  Eigen::Matrix3d j_inv = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d w = skew(phi);
  if (theta < 1e-9) {
    j_inv -= 0.5 * w;
  } else {
    j_inv += -0.5 * w +
             (1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta))) *
                 (w * w);
  }
  Eigen::Matrix<double, 6, 1> xi;
  xi.head<3>() = j_inv * t.block<3, 1>(0, 3);
  xi.tail<3>() = phi;
  return xi;
}

/// SE(3) exp (`vec2tran`): R = exp(phi^), t = J(phi) rho.
[[nodiscard]] inline Eigen::Matrix4d se3_exp(const Eigen::Matrix<double, 6, 1>& xi) {
  const Eigen::Vector3d rho = xi.head<3>(), phi = xi.tail<3>();
  const double theta = phi.norm();
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  const Eigen::Matrix3d w = skew(phi);
  Eigen::Matrix3d j = Eigen::Matrix3d::Identity();
  if (theta < 1e-9) {
    t.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity() + w;
    j += 0.5 * w;
  } else {
    t.block<3, 3>(0, 0) = Eigen::AngleAxisd(theta, phi / theta).toRotationMatrix();
    j += (1.0 - std::cos(theta)) / (theta * theta) * w +
         (theta - std::sin(theta)) / (theta * theta * theta) * (w * w);
  }
  t.block<3, 1>(0, 3) = j * rho;
  return t;
}

/// Inverse of a rigid 4x4 transform by transposition (pyboreas' `get_inverse_tf`).
[[nodiscard]] inline Eigen::Matrix4d rigid_inverse(const Eigen::Matrix4d& t) {
  Eigen::Matrix4d r = Eigen::Matrix4d::Identity();
  r.block<3, 3>(0, 0) = t.block<3, 3>(0, 0).transpose();
  r.block<3, 1>(0, 3) = -r.block<3, 3>(0, 0) * t.block<3, 1>(0, 3);
  return r;
}

}  // namespace radar_extract::eval::detail
