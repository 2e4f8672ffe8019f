// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/io/boreas_benchmark_poses.hpp>
#include <radar_extract/io/kitti_poses.hpp>
#include <radar_extract/io/tum_poses.hpp>
#include <radar_extract/odometry/scan_result.hpp>
#include <radar_extract/stamped_pose.hpp>

namespace radar_extract::odometry {

/// Trajectory file formats (the io layer owns the layouts).
enum class trajectory_format {
  tum,    ///< `timestamp_s x y z qx qy qz qw` of T_first_k
  kitti,  ///< row-major 3x4 of T_first_k, no time
  boreas  ///< pyboreas submission: `timestamp_us` + 3x4 of T_k_first
};

/// Parses "tum", "kitti" or "boreas"; throws input_error naming `where`.
[[nodiscard]] inline trajectory_format parse_trajectory_format(
    std::string_view name, const std::string& where = "format") {
  if (name == "tum") return trajectory_format::tum;
  if (name == "kitti") return trajectory_format::kitti;
  if (name == "boreas") return trajectory_format::boreas;
  throw input_error(
      where, "unknown trajectory format '" + std::string(name) + "' (valid: tum, kitti, boreas)");
}

/// The results as a trajectory of `T_first_k` at each scan's timestamp.
[[nodiscard]] inline trajectory to_trajectory(std::span<const scan_result> results) {
  trajectory out;
  out.reserve(results.size());
  for (const auto& r : results) out.push_back({r.timestamp_us, r.pose3});
  return out;
}

/// Writes the results in `format` to `path` (the io layer's writers).
inline void write_trajectory(const std::filesystem::path& path,
                             std::span<const scan_result> results, trajectory_format format) {
  const trajectory t = to_trajectory(results);
  switch (format) {
    case trajectory_format::tum:
      io::write_tum_poses(path, t);
      return;
    case trajectory_format::kitti: {
      std::vector<Eigen::Isometry3d> poses;
      poses.reserve(t.size());
      for (const auto& p : t) poses.push_back(p.pose);
      io::write_kitti_poses(path, poses);
      return;
    }
    case trajectory_format::boreas: {
      trajectory inv = t;
      for (auto& p : inv) p.pose = p.pose.inverse();
      io::write_boreas_benchmark_poses(path, inv);
      return;
    }
  }
}

}  // namespace radar_extract::odometry
