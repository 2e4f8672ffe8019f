// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <memory>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <ceres/cost_function.h>

#include <radar_extract/odometry/knot_jacobians.hpp>

namespace radar_extract::odometry {

/// A least-squares cost over 12 parameters (four blocks of 3) that can form its own Gauss-Newton
/// normal equations and its squared residual norm (`scan_points_cost`).
template <class T>
concept normal_equations_source = requires(const T& c, double const* const* x,
                                           Eigen::Matrix<double, 12, 12>& h,
                                           Eigen::Matrix<double, 12, 1>& g, double& rr) {
  c.normal_equations(x, h, g, rr);
  { c.squared_norm(x) } -> std::convertible_to<double>;
};

/// @brief A cost of many residuals r(x) (2 per matched point) presented to Ceres as 13, with the
/// same cost, gradient and Gauss-Newton Hessian at every evaluation, so Ceres' trust-region
/// steps are those of the full cost (up to rounding) while its Jacobian, scratch and linear
/// solve are 13 x 12 instead of 2N x 12 (their allocation was 40 % of the solve time).
/// With J^T J = V diag(l) V^T and g = J^T r: residuals y_i = v_i^T g / sqrt(l_i) (0 where
/// l_i is 0; g has no component there) and a last one sqrt(r^T r - |y|^2); Jacobian rows
/// sqrt(l_i) v_i^T and 0. Then J'^T J' = J^T J, J'^T r' = g and r'^T r' = r^T r. A
/// residual-only evaluation returns (0, ..., 0, |r|), the same cost.
template <normal_equations_source Inner>
class normal_equations_cost final : public ceres::CostFunction {
 public:
  explicit normal_equations_cost(std::unique_ptr<Inner> inner) : inner_(std::move(inner)) {
    mutable_parameter_block_sizes()->assign({3, 3, 3, 3});
    set_num_residuals(13);
  }

  /// The wrapped cost.
  [[nodiscard]] const Inner& inner() const noexcept { return *inner_; }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!wants_knot_jacobians(jacobians)) {
      std::fill(residuals, residuals + 12, 0.0);
      residuals[12] = std::sqrt(inner_->squared_norm(parameters));
      return true;
    }
    Eigen::Matrix<double, 12, 12> h;
    Eigen::Matrix<double, 12, 1> g;
    double rr = 0.0;
    inner_->normal_equations(parameters, h, g, rr);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(h);
    const auto& l = eig.eigenvalues();
    const auto& v = eig.eigenvectors();
    // Eigenvalues at rounding level of the largest are the null space of J.
    const double floor = 1e-14 * std::max(l.maxCoeff(), 0.0);
    double yy = 0.0;
    Eigen::Matrix<double, 12, 12> jrows = Eigen::Matrix<double, 12, 12>::Zero();
    for (int i = 0; i < 12; ++i) {
      residuals[i] = 0.0;
      if (!(l[i] > floor)) continue;
      const double root = std::sqrt(l[i]);
      residuals[i] = v.col(i).dot(g) / root;
      yy += residuals[i] * residuals[i];
      jrows.row(i) = root * v.col(i).transpose();
    }
    residuals[12] = std::sqrt(std::max(0.0, rr - yy));
    for_each_knot_jacobian(jacobians, [&](std::size_t b, double* jb) {
      const auto col = static_cast<Eigen::Index>(3 * b);
      for (int row = 0; row < 12; ++row)
        for (int k = 0; k < 3; ++k) jb[row * 3 + k] = jrows(row, col + k);
      for (int k = 0; k < 3; ++k) jb[12 * 3 + k] = 0.0;
    });
    return true;
  }

 private:
  std::unique_ptr<Inner> inner_;
};

}  // namespace radar_extract::odometry
