// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <string>

#include <radar_extract/error.hpp>
#include <radar_extract/odometry/ct_icp/association_settings.hpp>
#include <radar_extract/odometry/ct_icp/fallback_settings.hpp>
#include <radar_extract/odometry/ct_icp/map_settings.hpp>
#include <radar_extract/odometry/ct_icp/prior_settings.hpp>
#include <radar_extract/odometry/ct_icp/termination_settings.hpp>
#include <radar_extract/parameter.hpp>

namespace radar_extract::odometry {

/// @brief Every tunable of `ct_icp`, grouped by concern; the defaults follow the reference
/// pipelines (docs/odometry.md). Each group declares its text parameters next to its fields;
/// the keys are flat (`voxel_size_m`, not `map.voxel_size_m`), as users type them.
struct ct_icp_settings {
  map_settings map;
  association_settings association;
  prior_settings prior;
  termination_settings termination;
  fallback_settings fallback;

  /// Every text parameter, group by group (map, association, prior, termination, fallback).
  [[nodiscard]] static const parameter_table<ct_icp_settings>& parameters() {
    static const parameter_table<ct_icp_settings> table = [] {
      using s = ct_icp_settings;
      parameter_table<s> t;
      append_parameters(t, map_settings::parameters(), &s::map);
      append_parameters(t, association_settings::parameters(), &s::association);
      append_parameters(t, prior_settings::parameters(), &s::prior);
      append_parameters(t, termination_settings::parameters(), &s::termination);
      append_parameters(t, fallback_settings::parameters(), &s::fallback);
      return t;
    }();
    return table;
  }

  /// @brief The one validation step: every parameter against its range, then the bounds
  /// that join two settings. Throws input_error naming the first bad field
  /// (`ct_icp::settings.KEY`), its value and the allowed values.
  void validate() const {
    const std::string prefix = "ct_icp::settings.";
    check_parameters(parameters(), *this, prefix);
    // The coarse search and the gate walk voxels: bounded in voxels too.
    using a = association_settings;
    (void)check_real(association.initial_search_m, prefix + "initial_search_m",
                     {.min = 0.0,
                      .max = std::min(a::max_initial_search_m,
                                      a::max_initial_search_voxels * map.voxel_size_m)});
    (void)check_real(association.max_pair_distance_m, prefix + "max_pair_distance_m",
                     {.min = 1e-3,
                      .max = std::min(a::max_pair_distance_limit_m,
                                      a::max_pair_distance_voxels * map.voxel_size_m)});
    if (!(association.max_range_m > association.min_range_m))
      throw input_error(prefix + "min_range_m/max_range_m", "need 0 <= min < max");
    // The carried marginal is of knot k1 given knot k only (detail::marginalize).
    if (prior.marginalize_previous && prior.knots_per_scan > 1)
      throw input_error(prefix + "marginalize_previous/knots_per_scan",
                        "the sliding window needs knots_per_scan = 1");
    if (prior.end_knot_centres_stamp && prior.end_knot_fraction < 1.0)
      throw input_error(
          prefix + "end_knot_centres_stamp/end_knot_fraction",
          "choose one placement of the end knot (end_knot_centres_stamp = 0 for a fraction)");
    if (association.beam_covariance &&
        !(association.beam_width_deg > 0.0 &&
          association.beam_range_sigma_m + association.beam_floor_m > 0.0))
      throw input_error(prefix + "beam_covariance",
                        "needs beam_width_deg > 0 and beam_range_sigma_m or beam_floor_m > 0 "
                        "(the odometry program takes them from the dataset's sensor)");
    if (association.beam_covariance && association.beam_absolute &&
        !(association.beam_floor_m > 0.0))
      throw input_error(prefix + "beam_absolute", "needs beam_floor_m > 0 (the weight's unit)");
    if (termination.max_iterations < termination.min_iterations)
      throw input_error(prefix + "min_iterations/max_iterations", "need 1 <= min <= max");
  }
};

}  // namespace radar_extract::odometry
