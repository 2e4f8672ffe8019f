// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <radar_extract/odometry/se2_lie.hpp>

namespace radar_extract::odometry {

/// @brief The WNOA (constant-velocity GP) interpolation weights at time tau in (0, dt] after
/// knot k, in closed form (Barfoot, State Estimation, 11.1.4; Qc cancels for diagonal Qc).
/// Computed once per azimuth time, in double, then reused for every point of that azimuth.
struct gp_weights {
  double lambda12 = 0.0, psi11 = 0.0, psi12 = 0.0;  ///< pose row
  double lambda22 = 0.0, psi21 = 0.0, psi22 = 0.0;  ///< velocity row

  /// Weights at `tau` seconds after knot k, with knots `dt` seconds apart (dt > 0).
  [[nodiscard]] static gp_weights at(double tau, double dt) noexcept {
    const double r = tau / dt;
    gp_weights w;
    w.psi11 = 3.0 * r * r - 2.0 * r * r * r;
    w.psi12 = tau * (r * r - r);
    w.psi21 = 6.0 * (r - r * r) / dt;
    w.psi22 = 3.0 * r * r - 2.0 * r;
    w.lambda12 = tau - dt * w.psi11 - w.psi12;
    w.lambda22 = 1.0 - dt * w.psi21 - w.psi22;
    return w;
  }
};

/// How the pose between two knots is obtained.
enum class interpolation {
  gp,                ///< WNOA GP interpolation from both knots' poses and velocities
  constant_velocity  ///< T(t) = T_{k+1} exp((t - t_{k+1}) V_{k+1}): the newer knot only
};

/// The local variable xi_tau = log(T_k^-1 T(tau)) of the GP interpolation:
/// lambda12 V_k + psi11 xi_21 + psi12 J_r^-1(xi_21) V_k1, with xi_21 = log(T_k^-1 T_k1).
template <class T>
[[nodiscard]] vec3<T> gp_local(const vec3<T>& xi21, const vec3<T>& jinv_v1, const vec3<T>& v0,
                               const gp_weights& w) {
  return T(w.lambda12) * v0 + T(w.psi11) * xi21 + T(w.psi12) * jinv_v1;
}

/// Pose T(tau) = T_k exp(xi_tau) between knots (pose_k, vel_k) and (pose_k1, vel_k1), where
/// the velocities are body twists (forward speed, lateral speed, yaw rate).
template <class T>
[[nodiscard]] vec3<T> gp_interpolate_pose(const vec3<T>& pose0, const vec3<T>& vel0,
                                          const vec3<T>& pose1, const vec3<T>& vel1,
                                          const gp_weights& w) {
  const vec3<T> xi21 = se2_log<T>(se2_between<T>(pose0, pose1));
  const vec3<T> jv1 = se2_right_jacobian_inverse<T>(xi21) * vel1;
  return se2_compose<T>(pose0, se2_exp<T>(gp_local<T>(xi21, jv1, vel0, w)));
}

/// Body twist V(tau) = J_r(xi_tau) xi_dot_tau between the same knots.
template <class T>
[[nodiscard]] vec3<T> gp_interpolate_velocity(const vec3<T>& pose0, const vec3<T>& vel0,
                                              const vec3<T>& pose1, const vec3<T>& vel1,
                                              const gp_weights& w) {
  const vec3<T> xi21 = se2_log<T>(se2_between<T>(pose0, pose1));
  const vec3<T> jv1 = se2_right_jacobian_inverse<T>(xi21) * vel1;
  const vec3<T> xi = gp_local<T>(xi21, jv1, vel0, w);
  const vec3<T> xi_dot = T(w.lambda22) * vel0 + T(w.psi21) * xi21 + T(w.psi22) * jv1;
  return se2_right_jacobian<T>(xi) * xi_dot;
}

/// Constant-velocity extrapolation T(t) = T_ref exp(dt V) (dt may be negative).
template <class T>
[[nodiscard]] vec3<T> cv_extrapolate_pose(const vec3<T>& pose, const vec3<T>& vel, double dt) {
  return se2_compose<T>(pose, se2_exp<T>(vec3<T>(T(dt) * vel)));
}

}  // namespace radar_extract::odometry
