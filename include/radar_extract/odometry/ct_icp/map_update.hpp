// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <radar_extract/odometry/ct_icp/scan_preparation.hpp>
#include <radar_extract/odometry/ct_icp/settings.hpp>
#include <radar_extract/odometry/ct_icp/window.hpp>
#include <radar_extract/odometry/gp_interpolation.hpp>
#include <radar_extract/odometry/voxel_submap.hpp>

namespace radar_extract::odometry::detail {

/// The same points, each voxel's middle point (in the given azimuth order) moved to the
/// front, the others after them in their order; a voxel's first insert is its median.
[[nodiscard]] inline std::vector<Eigen::Vector2d> median_first_per_voxel(
    const voxel_submap& map, const std::vector<Eigen::Vector2d>& world) {
  std::vector<std::uint64_t> keys(world.size());
  std::unordered_map<std::uint64_t, std::size_t> count;
  count.reserve(world.size());
  for (std::size_t i = 0; i < world.size(); ++i) {
    keys[i] = map.voxel_key(world[i]);
    ++count[keys[i]];
  }
  std::unordered_map<std::uint64_t, std::size_t> seen;
  seen.reserve(count.size());
  std::vector<Eigen::Vector2d> medians, rest;
  medians.reserve(count.size());
  rest.reserve(world.size());
  for (std::size_t i = 0; i < world.size(); ++i) {
    // The lower middle for an even count: (n - 1) / 2 points come before it.
    if (seen[keys[i]]++ == (count[keys[i]] - 1) / 2)
      medians.push_back(world[i]);
    else
      rest.push_back(world[i]);
  }
  medians.insert(medians.end(), rest.begin(), rest.end());
  return medians;
}

/// Ages the map, then inserts the scan placed with the window's trajectory (so the map
/// holds the last `map_lifetime_scans` scans). `w` all zero (`as_is`):
/// the first scan, unknown motion, placed at `k0`. `age_first`: age the map before.
inline void update_map(voxel_submap& map, const prepared& prep, const knot& k0, const window& w,
                       bool age_first, const ct_icp_settings& settings) {
  if (age_first) map.age();
  std::vector<Eigen::Vector2d> world;
  world.reserve(prep.q.size());
  const bool as_is = (w.t1 == 0 && w.t0 == 0);
  for (std::size_t g = 0; g + 1 < prep.group_begin.size(); ++g) {
    vec3<double> pose = k0.pose, vel = vec3<double>::Zero();
    if (!as_is) {
      const segment_time st = locate(w, prep.group_t[g], settings.prior.mode);
      pose = pose_at(w, st);
      if (settings.association.doppler_beta != 0.0) vel = velocity_at(w, st);
    }
    const double c = std::cos(pose[2]), s = std::sin(pose[2]);
    for (std::size_t i = prep.group_begin[g]; i < prep.group_begin[g + 1]; ++i) {
      const Eigen::Vector2d q = corrected(prep, i, vel, settings.association.doppler_beta);
      world.emplace_back(pose[0] + c * q.x() - s * q.y(), pose[1] + s * q.x() + c * q.y());
    }
  }
  if (settings.map.insert_order == map_insert_order::strongest) {
    std::vector<std::size_t> order(world.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return prep.intensity[a] > prep.intensity[b];
    });
    std::vector<Eigen::Vector2d> sorted;
    sorted.reserve(world.size());
    for (std::size_t i : order) sorted.push_back(world[i]);
    world = std::move(sorted);
  } else if (settings.map.insert_order == map_insert_order::latest_azimuth) {
    std::reverse(world.begin(), world.end());
  } else if (settings.map.insert_order == map_insert_order::median_azimuth) {
    world = median_first_per_voxel(map, world);
  }
  map.insert(world);
}

}  // namespace radar_extract::odometry::detail
