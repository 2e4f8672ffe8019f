// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <optional>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <ceres/autodiff_cost_function.h>

#include <radar_extract/error.hpp>
#include <radar_extract/odometry/se2_lie.hpp>

namespace radar_extract::odometry {

/// 6x6 matrices over one knot's (x, y, theta, forward, lateral, yaw rate).
using knot_matrix = Eigen::Matrix<double, 6, 6>;

/// @brief A joint Gaussian prior on one knot's pose and twist: r = R (x - mean) with R^T R the
/// information matrix and x = (x, y, theta, v_forward, v_lateral, yaw rate) as the solver
/// stores them (heading difference wrapped). It carries the previous window's marginal into
/// the next window (a sliding-window filter, as vtr3 HEAD and steam_icp do), so the new scan's
/// early points can still move the previous knot.
class knot_prior {
 public:
  /// @param pose      prior mean pose (x, y, theta)
  /// @param vel       prior mean twist
  /// @param sqrt_info R with R^T R = the information matrix (finite)
  knot_prior(const vec3<double>& pose, const vec3<double>& vel, const knot_matrix& sqrt_info)
      : pose_(pose), vel_(vel), r_(sqrt_info) {
    if (!pose.allFinite() || !vel.allFinite() || !sqrt_info.allFinite())
      throw input_error("knot_prior", "mean and square-root information must be finite");
  }

  /// Ceres residual (6); blocks pose[3], vel[3].
  template <class T>
  bool operator()(const T* pose, const T* vel, T* residual) const {
    Eigen::Matrix<T, 6, 1> d;
    d[0] = pose[0] - T(pose_[0]);
    d[1] = pose[1] - T(pose_[1]);
    d[2] = wrap(T(pose[2] - T(pose_[2])));
    for (int i = 0; i < 3; ++i) d[3 + i] = vel[i] - T(vel_[i]);
    const Eigen::Matrix<T, 6, 1> r = r_.cast<T>() * d;
    for (int i = 0; i < 6; ++i) residual[i] = r[i];
    return true;
  }

  /// A Ceres cost on (pose, vel); Ceres takes ownership.
  [[nodiscard]] static ceres::CostFunction* make_cost(const vec3<double>& pose,
                                                      const vec3<double>& vel,
                                                      const knot_matrix& sqrt_info) {
    return new ceres::AutoDiffCostFunction<knot_prior, 6, 3, 3>(
        new knot_prior(pose, vel, sqrt_info));
  }

  /// R (upper triangular) with R^T R = `info`, or nothing if `info` is not positive definite
  /// or not finite.
  [[nodiscard]] static std::optional<knot_matrix> sqrt_information(const knot_matrix& info) {
    if (!info.allFinite()) return std::nullopt;
    const knot_matrix sym = 0.5 * (info + info.transpose());
    const Eigen::LLT<knot_matrix> llt(sym);
    if (llt.info() != Eigen::Success) return std::nullopt;
    knot_matrix r = llt.matrixU();
    if (!r.allFinite() || !(r.diagonal().minCoeff() > 0.0)) return std::nullopt;
    return r;
  }

  /// The information of the second knot after marginalising the first from the 12x12
  /// information `h` over (knot 0, knot 1): the Schur complement H11 - H10 H00^-1 H01.
  [[nodiscard]] static std::optional<knot_matrix> marginal_information(
      const Eigen::Matrix<double, 12, 12>& h) {
    if (!h.allFinite()) return std::nullopt;
    const knot_matrix h00 = h.topLeftCorner<6, 6>();
    const Eigen::LDLT<knot_matrix> ldlt(0.5 * (h00 + h00.transpose()));
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return std::nullopt;
    const knot_matrix m = h.bottomRightCorner<6, 6>() -
                          h.bottomLeftCorner<6, 6>() * ldlt.solve(h.topRightCorner<6, 6>());
    if (!m.allFinite()) return std::nullopt;
    return knot_matrix(0.5 * (m + m.transpose()));
  }

 private:
  vec3<double> pose_;
  vec3<double> vel_;
  knot_matrix r_;
};

}  // namespace radar_extract::odometry
