// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>

#include <radar_extract/odometry/voxel_submap.hpp>
#include <radar_extract/parameter.hpp>

namespace radar_extract::odometry {

/// In which order a scan's points enter the sub-map. With the `first` map point rule the first
/// point of a voxel stays, so the order decides which return represents the voxel. `azimuth`:
/// in azimuth (time) order, so a target smeared over several azimuths by the beam width is
/// kept at its earliest azimuth, a tangential bias that turns into a heading bias
/// (docs/odometry.md, "The Oxford heading bias"); `latest_azimuth`: the reverse (the latest
/// azimuth is kept; a diagnosis of that bias); `strongest`: strongest return first, i.e. the
/// beam's peak, with ties in azimuth order; `median_azimuth`: of a scan's returns in a voxel,
/// the middle one in azimuth order first, so the kept point is a measured return from the
/// middle of the smear, symmetric in azimuth.
enum class map_insert_order { azimuth, latest_azimuth, strongest, median_azimuth };

/// @brief The sub-map: its voxels, how long points live and which point represents a voxel.
struct map_settings {
  double voxel_size_m = 1.0;   ///< sub-map voxel edge
  int map_lifetime_scans = 3;  ///< scans a map point lives without being refreshed
  /// Points kept per voxel. 1 (vtr3): the first point only, so the point-to-point residual
  /// is quantised by the voxel; more (CT-ICP / KISS-ICP style) keeps the map dense.
  std::size_t max_points_per_voxel = 1;
  double min_point_spacing_m = 0.0;  ///< a new map point must be this far from kept ones
  /// What a refreshed map point becomes: the first point kept (vtr3), the centroid of the
  /// merged points, of those in the life window, or the one nearest the voxel centre.
  map_point_rule map_rule = map_point_rule::first;
  /// Which of a scan's returns in a voxel enters the map first (`map_insert_order`).
  map_insert_order insert_order = map_insert_order::azimuth;

  /// The voxel's bounds (its inverse scales every voxel index) and the bounds of the
  /// settings that drive memory-heavy work.
  static constexpr double min_voxel_size_m = 0.01, max_voxel_size_m = 100.0;
  static constexpr int max_lifetime_scans = 1000;
  static constexpr std::size_t max_points_per_voxel_limit = 1000;

  /// The text parameters (`--param icp.KEY`, Python keywords), with their ranges.
  [[nodiscard]] static parameter_table<map_settings> parameters() {
    using s = map_settings;
    return {
        real_parameter<s>("voxel_size_m", "sub-map voxel edge (m)", &s::voxel_size_m,
                          {.min = min_voxel_size_m, .max = max_voxel_size_m}),
        count_parameter<s>("map_lifetime_scans", "scans a map point lives without being refreshed",
                           &s::map_lifetime_scans, {.min = 1, .max = max_lifetime_scans}),
        count_parameter<s>("max_points_per_voxel", "points kept per voxel (1: vtr3)",
                           &s::max_points_per_voxel, {.min = 1, .max = max_points_per_voxel_limit}),
        real_parameter<s>("min_point_spacing_m",
                          "a new map point must be this far from kept ones (m)",
                          &s::min_point_spacing_m, {.min = 0.0, .max = max_voxel_size_m}),
        choice_parameter<s>("map_point_rule", "what a refreshed map point becomes", &s::map_rule,
                            {{"first", map_point_rule::first},
                             {"centroid", map_point_rule::centroid},
                             {"window_centroid", map_point_rule::window_centroid},
                             {"closest_to_centre", map_point_rule::closest_to_centre},
                             {"first_scan_centroid", map_point_rule::first_scan_centroid}}),
        choice_parameter<s>("map_insert_order", "which of a scan's returns in a voxel enters first",
                            &s::insert_order,
                            {{"azimuth", map_insert_order::azimuth},
                             {"latest_azimuth", map_insert_order::latest_azimuth},
                             {"strongest", map_insert_order::strongest},
                             {"median_azimuth", map_insert_order::median_azimuth}}),
    };
  }
};

}  // namespace radar_extract::odometry
