// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cmath>
#include <string>

#include <ceres/autodiff_cost_function.h>

#include <radar_extract/error.hpp>

namespace radar_extract::odometry {

/// @brief A Gaussian prior on one knot's body twist, whitened by per-axis standard
/// deviations; it keeps the window well posed when a scan gives no information.
class velocity_prior {
 public:
  /// @param mean  the prior twist
  /// @param sigma standard deviation per axis, each > 0
  velocity_prior(const std::array<double, 3>& mean, const std::array<double, 3>& sigma)
      : mean_(mean) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(sigma[i] > 0.0) || !std::isfinite(sigma[i]))
        throw input_error("velocity_prior: sigma[" + std::to_string(i) + "]", "must be positive");
      inv_sigma_[i] = 1.0 / sigma[i];
    }
  }

  /// Ceres residual (3): (v - mean) / sigma.
  template <class T>
  bool operator()(const T* vel, T* residual) const {
    for (std::size_t i = 0; i < 3; ++i) residual[i] = T(inv_sigma_[i]) * (vel[i] - T(mean_[i]));
    return true;
  }

  /// A Ceres cost on one velocity block; Ceres takes ownership.
  [[nodiscard]] static ceres::CostFunction* make_cost(const std::array<double, 3>& mean,
                                                      const std::array<double, 3>& sigma) {
    return new ceres::AutoDiffCostFunction<velocity_prior, 3, 3>(new velocity_prior(mean, sigma));
  }

 private:
  std::array<double, 3> mean_;
  std::array<double, 3> inv_sigma_{};
};

}  // namespace radar_extract::odometry
