// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <optional>

#include <Eigen/Core>
#include <ceres/crs_matrix.h>
#include <ceres/problem.h>

#include <radar_extract/odometry/knot_prior.hpp>

namespace radar_extract::odometry::detail {

inline constexpr double locked_information = 1e12;  ///< a locked pose, as information

/// The information of knot k1 = (p1, v1) with knot k = (p0, v0) marginalised out, from the
/// Gauss-Newton Hessian J^T J of `problem` at its current values (IRLS weights included).
/// A locked p0 counts as known.
[[nodiscard]] inline std::optional<knot_matrix> marginalize(ceres::Problem& problem, double* p0,
                                                            double* v0, double* p1, double* v1,
                                                            bool p0_locked) {
  if (p0_locked) problem.SetParameterBlockVariable(p0);
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = {p0, v0, p1, v1};
  ceres::CRSMatrix jac;
  const bool ok = problem.Evaluate(eo, nullptr, nullptr, nullptr, &jac);
  if (p0_locked) problem.SetParameterBlockConstant(p0);
  if (!ok || jac.num_cols != 12) return std::nullopt;
  Eigen::Matrix<double, 12, 12> h = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix<double, 12, 1> row;
  for (std::size_t r = 0; r + 1 < jac.rows.size(); ++r) {
    row.setZero();
    for (auto k = static_cast<std::size_t>(jac.rows[r]);
         k < static_cast<std::size_t>(jac.rows[r + 1]); ++k)
      row[jac.cols[k]] = jac.values[k];
    h.noalias() += row * row.transpose();
  }
  if (p0_locked) h.topLeftCorner<3, 3>().diagonal().array() += locked_information;
  return knot_prior::marginal_information(h);
}

}  // namespace radar_extract::odometry::detail
