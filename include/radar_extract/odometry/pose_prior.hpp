// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cmath>
#include <string>

#include <ceres/autodiff_cost_function.h>

#include <radar_extract/error.hpp>
#include <radar_extract/odometry/se2_lie.hpp>

namespace radar_extract::odometry {

/// @brief A Gaussian prior on one knot's pose, r = (mean^-1 pose) / sigma per axis (local
/// frame, heading wrapped): it carries the previous window's estimate into the next one.
class pose_prior {
 public:
  /// @param mean  the prior pose (x, y, theta)
  /// @param sigma standard deviation per axis, each > 0
  pose_prior(const vec3<double>& mean, const std::array<double, 3>& sigma) : mean_(mean) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(sigma[i] > 0.0) || !std::isfinite(sigma[i]))
        throw input_error("pose_prior: sigma[" + std::to_string(i) + "]", "must be positive");
      inv_sigma_[i] = 1.0 / sigma[i];
    }
  }

  /// Ceres residual (3).
  template <class T>
  bool operator()(const T* pose, T* residual) const {
    const vec3<T> d = se2_between<T>(mean_.cast<T>(), vec3<T>(pose[0], pose[1], pose[2]));
    residual[0] = T(inv_sigma_[0]) * d[0];
    residual[1] = T(inv_sigma_[1]) * d[1];
    residual[2] = T(inv_sigma_[2]) * wrap(d[2]);
    return true;
  }

  /// A Ceres cost on one pose block; Ceres takes ownership.
  [[nodiscard]] static ceres::CostFunction* make_cost(const vec3<double>& mean,
                                                      const std::array<double, 3>& sigma) {
    return new ceres::AutoDiffCostFunction<pose_prior, 3, 3>(new pose_prior(mean, sigma));
  }

 private:
  vec3<double> mean_;
  std::array<double, 3> inv_sigma_{};
};

}  // namespace radar_extract::odometry
