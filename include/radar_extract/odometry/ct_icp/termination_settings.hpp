// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <numbers>
#include <string>
#include <string_view>

#include <radar_extract/parameter.hpp>

namespace radar_extract::odometry {

/// @brief When the ICP loop of a window stops: step counts and the convergence thresholds
/// on the end pose's update.
struct termination_settings {
  int min_iterations = 2;     ///< ICP steps before convergence may be declared
  int max_iterations = 30;    ///< ICP step cap
  int solver_iterations = 3;  ///< Ceres iterations per ICP step
  double converge_translation_m = 0.01;
  double converge_rotation_rad = 0.1 * std::numbers::pi / 180.0;

  static constexpr int max_iteration_limit = 1000;

  /// The text parameters (`--param icp.KEY`, Python keywords), with their ranges;
  /// `converge_rotation_deg` is the rotation threshold in degrees.
  [[nodiscard]] static parameter_table<termination_settings> parameters() {
    using s = termination_settings;
    parameter<s> rotation =
        real_parameter<s>("converge_rotation_deg", "converged below this heading update (deg)",
                          &s::converge_rotation_rad, positive);
    rotation.set = [](s& x, std::string_view v, const std::string& at) {
      x.converge_rotation_rad = parse_real(v, at, positive) * std::numbers::pi / 180.0;
    };
    rotation.get = [](const s& x) {
      return radar_extract::detail::value_text(x.converge_rotation_rad * 180.0 / std::numbers::pi);
    };
    return {
        count_parameter<s>("min_iterations", "ICP steps before convergence may be declared",
                           &s::min_iterations, {.min = 1, .max = max_iteration_limit}),
        count_parameter<s>("max_iterations", "ICP step cap", &s::max_iterations,
                           {.min = 1, .max = max_iteration_limit}),
        count_parameter<s>("solver_iterations", "Ceres iterations per ICP step",
                           &s::solver_iterations, {.min = 1, .max = max_iteration_limit}),
        real_parameter<s>("converge_translation_m", "converged below this end-pose update (m)",
                          &s::converge_translation_m, positive),
        rotation,
    };
  }
};

}  // namespace radar_extract::odometry
