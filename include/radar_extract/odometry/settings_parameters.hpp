// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/odometry/ct_icp.hpp>
#include <radar_extract/parse_value.hpp>

namespace radar_extract::odometry {

/// The `key` names `apply_parameter` accepts, for help texts.
[[nodiscard]] inline std::vector<std::string> settings_parameter_names() {
  return {"voxel_size_m",
          "map_lifetime_scans",
          "max_pair_distance_m",
          "loss",
          "loss_scale_m",
          "interpolation",
          "motion_compensation",
          "doppler_beta",
          "qc_forward",
          "qc_lateral",
          "qc_yaw",
          "min_range_m",
          "max_range_m",
          "min_points",
          "min_matches",
          "max_iterations",
          "solver_iterations",
          "initial_search_m",
          "bootstrap",
          "degeneracy_ratio",
          "degenerate_hold_heading",
          "gate_reset_after",
          "min_points_ratio",
          "velocity_prior_sigma_linear",
          "velocity_prior_sigma_yaw",
          "max_velocity_change_mps",
          "marginalize_previous",
          "marginal_scale",
          "lock_previous_pose",
          "previous_pose_sigma_xy",
          "previous_pose_sigma_yaw",
          "bootstrap_free_start",
          "min_iterations",
          "converge_translation_m",
          "converge_rotation_deg",
          "max_points_per_voxel",
          "min_point_spacing_m",
          "points_reference_scans",
          "map_point_rule",
          "map_insert_order",
          "initial_search_rad",
          "keep_flagged_scans_out_of_map",
          "reseed_map_after",
          "max_prior_offset_m",
          "max_prior_offset_deg",
          "min_inlier_ratio"};
}

/// @brief Sets one `ct_icp::settings` field from text (`loss`: l2|cauchy|huber,
/// `interpolation`: gp|cv, `map_insert_order`: azimuth|latest_azimuth|strongest|median_azimuth,
/// `map_point_rule`: first|centroid|window_centroid|closest_to_centre|first_scan_centroid,
/// booleans: true|false|1|0|on|off|yes|no; integers must fit an int). Throws input_error
/// naming the key.
inline void apply_parameter(ct_icp::settings& s, std::string_view key, std::string_view value) {
  const std::string where = "odometry parameter '" + std::string(key) + "'";
  auto real = [&]() { return parse_real(value, where); };
  // Integer settings are ints or sizes: refuse what an int cannot hold instead of narrowing.
  auto whole = [&]() { return static_cast<int>(parse_count(value, where, {.max = int_max})); };
  auto boolean = [&]() { return parse_bool(value, where); };
  if (key == "voxel_size_m")
    s.voxel_size_m = real();
  else if (key == "map_lifetime_scans")
    s.map_lifetime_scans = static_cast<int>(whole());
  else if (key == "max_pair_distance_m")
    s.max_pair_distance_m = real();
  else if (key == "loss") {
    if (value == "l2")
      s.loss = robust_loss::l2;
    else if (value == "cauchy")
      s.loss = robust_loss::cauchy;
    else if (value == "huber")
      s.loss = robust_loss::huber;
    else
      throw input_error(where, "valid: l2, cauchy, huber");
  } else if (key == "loss_scale_m")
    s.loss_scale_m = real();
  else if (key == "interpolation") {
    if (value == "gp")
      s.mode = interpolation::gp;
    else if (value == "cv")
      s.mode = interpolation::constant_velocity;
    else
      throw input_error(where, "valid: gp, cv");
  } else if (key == "motion_compensation")
    s.motion_compensation = boolean();
  else if (key == "doppler_beta")
    s.doppler_beta = real();
  else if (key == "qc_forward")
    s.qc[0] = real();
  else if (key == "qc_lateral")
    s.qc[1] = real();
  else if (key == "qc_yaw")
    s.qc[2] = real();
  else if (key == "min_range_m")
    s.min_range_m = real();
  else if (key == "max_range_m")
    s.max_range_m = real();
  else if (key == "min_points")
    s.min_points = static_cast<std::size_t>(whole());
  else if (key == "min_matches")
    s.min_matches = static_cast<std::size_t>(whole());
  else if (key == "max_iterations")
    s.max_iterations = static_cast<int>(whole());
  else if (key == "solver_iterations")
    s.solver_iterations = static_cast<int>(whole());
  else if (key == "initial_search_m")
    s.initial_search_m = real();
  else if (key == "bootstrap")
    s.bootstrap = boolean();
  else if (key == "degeneracy_ratio")
    s.degeneracy_ratio = real();
  else if (key == "degenerate_hold_heading")
    s.degenerate_hold_heading = boolean();
  else if (key == "gate_reset_after")
    s.gate_reset_after = static_cast<int>(whole());
  else if (key == "min_points_ratio")
    s.min_points_ratio = real();
  else if (key == "velocity_prior_sigma_linear")
    s.velocity_prior_sigma[0] = s.velocity_prior_sigma[1] = real();
  else if (key == "velocity_prior_sigma_yaw")
    s.velocity_prior_sigma[2] = real();
  else if (key == "max_velocity_change_mps")
    s.max_velocity_change_mps = real();
  else if (key == "marginalize_previous")
    s.marginalize_previous = boolean();
  else if (key == "marginal_scale")
    s.marginal_scale = real();
  else if (key == "lock_previous_pose")
    s.lock_previous_pose = boolean();
  else if (key == "previous_pose_sigma_xy")
    s.previous_pose_sigma[0] = s.previous_pose_sigma[1] = real();
  else if (key == "previous_pose_sigma_yaw")
    s.previous_pose_sigma[2] = real();
  else if (key == "bootstrap_free_start")
    s.bootstrap_free_start = boolean();
  else if (key == "min_iterations")
    s.min_iterations = static_cast<int>(whole());
  else if (key == "converge_translation_m")
    s.converge_translation_m = real();
  else if (key == "max_points_per_voxel")
    s.max_points_per_voxel = static_cast<std::size_t>(whole());
  else if (key == "points_reference_scans")
    s.points_reference_scans = static_cast<std::size_t>(whole());
  else if (key == "min_point_spacing_m")
    s.min_point_spacing_m = real();
  else if (key == "map_point_rule") {
    if (value == "first")
      s.map_rule = map_point_rule::first;
    else if (value == "centroid")
      s.map_rule = map_point_rule::centroid;
    else if (value == "window_centroid")
      s.map_rule = map_point_rule::window_centroid;
    else if (value == "closest_to_centre")
      s.map_rule = map_point_rule::closest_to_centre;
    else if (value == "first_scan_centroid")
      s.map_rule = map_point_rule::first_scan_centroid;
    else
      throw input_error(
          where, "not first|centroid|window_centroid|closest_to_centre|first_scan_centroid: '" +
                     std::string(value) + "'");
  } else if (key == "map_insert_order") {
    if (value == "azimuth")
      s.insert_order = map_insert_order::azimuth;
    else if (value == "latest_azimuth")
      s.insert_order = map_insert_order::latest_azimuth;
    else if (value == "strongest")
      s.insert_order = map_insert_order::strongest;
    else if (value == "median_azimuth")
      s.insert_order = map_insert_order::median_azimuth;
    else
      throw input_error(where, "not azimuth|latest_azimuth|strongest|median_azimuth: '" +
                                   std::string(value) + "'");
  } else if (key == "converge_rotation_deg")
    s.converge_rotation_rad = real() * std::numbers::pi / 180.0;
  else if (key == "initial_search_rad")
    s.initial_search_rad = real();
  else if (key == "keep_flagged_scans_out_of_map")
    s.keep_flagged_scans_out_of_map = boolean();
  else if (key == "reseed_map_after")
    s.reseed_map_after = static_cast<int>(whole());
  else if (key == "max_prior_offset_m")
    s.max_prior_offset_m = real();
  else if (key == "max_prior_offset_deg")
    s.max_prior_offset_deg = real();
  else if (key == "min_inlier_ratio")
    s.min_inlier_ratio = real();
  else {
    std::string names;
    for (const auto& n : settings_parameter_names()) names += (names.empty() ? "" : ", ") + n;
    throw input_error(where, "unknown; valid: " + names);
  }
}

}  // namespace radar_extract::odometry
