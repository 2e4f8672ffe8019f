// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <filesystem>
#include <istream>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include <radar_extract/error.hpp>
#include <radar_extract/io/detail/text_fields.hpp>

namespace radar_extract::io {

/// @brief Reads a KITTI pose file: one pose per line, the 12 values of a row-major 3x4
/// matrix (`T_world_k`, first pose usually identity) separated by spaces.
/// Blank lines are skipped. @throws input_error naming `name`, the line and the field.
[[nodiscard]] inline std::vector<Eigen::Isometry3d> read_kitti_poses(std::istream& in,
                                                                     const std::string& name) {
  detail::line_reader lines(in, name);
  std::string line;
  std::vector<std::string_view> fields;
  std::vector<Eigen::Isometry3d> out;
  while (lines.next(line)) {
    if (detail::is_blank(line)) continue;
    detail::split_whitespace(line, fields);
    const std::string where = lines.where();
    detail::expect_fields(fields.size(), 12, where);
    out.push_back(detail::parse_pose_3x4(fields, 0, where));
  }
  return out;
}

/// Reads a KITTI pose file.
[[nodiscard]] inline std::vector<Eigen::Isometry3d> read_kitti_poses(
    const std::filesystem::path& path) {
  auto in = detail::open_text(path);
  return read_kitti_poses(in, path.string());
}

/// Writes poses in the KITTI layout (shortest round-trip decimals: read(write(x)) == x).
inline void write_kitti_poses(std::ostream& out, std::span<const Eigen::Isometry3d> poses) {
  for (const auto& p : poses) {
    detail::write_pose_3x4(out, p, ' ');
    out << '\n';
  }
}

/// Writes a KITTI pose file.
inline void write_kitti_poses(const std::filesystem::path& path,
                              std::span<const Eigen::Isometry3d> poses) {
  auto out = detail::create_text(path);
  write_kitti_poses(out, poses);
  out.flush();
  detail::check_written(out, path.string());
}

}  // namespace radar_extract::io
