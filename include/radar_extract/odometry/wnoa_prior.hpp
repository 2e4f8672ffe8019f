// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cmath>
#include <string>

#include <ceres/autodiff_cost_function.h>

#include <radar_extract/error.hpp>
#include <radar_extract/odometry/se2_lie.hpp>

namespace radar_extract::odometry {

/// @brief The white-noise-on-acceleration prior between two knots (pose and body twist each)
/// as a whitened Ceres residual: r^T r = e^T Q(dt)^-1 e with
/// e_pose = xi_21 - dt V_k, e_vel = J_r^-1(xi_21) V_k1 - V_k, xi_21 = log(T_k^-1 T_k1).
/// Ceres calls the functor through operator() (its required interface).
class wnoa_prior {
 public:
  /// @param dt_s knot spacing in seconds (> 0)
  /// @param qc   power spectral density per axis (forward, lateral, yaw), each > 0
  wnoa_prior(double dt_s, const std::array<double, 3>& qc) : dt_(dt_s) {
    if (!(dt_s > 0.0) || !std::isfinite(dt_s))
      throw input_error("wnoa_prior: dt_s", "knot spacing must be positive and finite");
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(qc[i] > 0.0) || !std::isfinite(qc[i]))
        throw input_error("wnoa_prior: qc[" + std::to_string(i) + "]", "must be positive");
      pose_scale_[i] = std::sqrt(12.0 / (qc[i] * dt_s * dt_s * dt_s));
      vel_scale_[i] = 1.0 / std::sqrt(qc[i] * dt_s);
    }
  }

  /// The unwhitened errors (e_pose, e_vel) stacked in `e[6]`.
  template <class T>
  void error(const T* pose0, const T* vel0, const T* pose1, const T* vel1, T* e) const {
    const vec3<T> p0(pose0[0], pose0[1], pose0[2]), p1(pose1[0], pose1[1], pose1[2]);
    const vec3<T> v0(vel0[0], vel0[1], vel0[2]), v1(vel1[0], vel1[1], vel1[2]);
    const vec3<T> xi21 = se2_log<T>(se2_between<T>(p0, p1));
    const vec3<T> ep = xi21 - T(dt_) * v0;
    const vec3<T> ev = se2_right_jacobian_inverse<T>(xi21) * v1 - v0;
    for (int i = 0; i < 3; ++i) {
      e[i] = ep[i];
      e[3 + i] = ev[i];
    }
  }

  /// Ceres residual (6): per axis r_p = sqrt(12/(q dt^3)) (e_p - dt/2 e_v), r_v = e_v/sqrt(q dt).
  template <class T>
  bool operator()(const T* pose0, const T* vel0, const T* pose1, const T* vel1, T* residual) const {
    T e[6];
    error(pose0, vel0, pose1, vel1, e);
    for (std::size_t i = 0; i < 3; ++i) {
      residual[i] = T(pose_scale_[i]) * (e[i] - T(0.5 * dt_) * e[3 + i]);
      residual[3 + i] = T(vel_scale_[i]) * e[3 + i];
    }
    return true;
  }

  /// A Ceres cost (blocks pose_k[3], vel_k[3], pose_k1[3], vel_k1[3]); Ceres takes ownership.
  [[nodiscard]] static ceres::CostFunction* make_cost(double dt_s,
                                                      const std::array<double, 3>& qc) {
    return new ceres::AutoDiffCostFunction<wnoa_prior, 6, 3, 3, 3, 3>(new wnoa_prior(dt_s, qc));
  }

 private:
  double dt_;
  std::array<double, 3> pose_scale_{};
  std::array<double, 3> vel_scale_{};
};

}  // namespace radar_extract::odometry
