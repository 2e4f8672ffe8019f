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
#include <radar_extract/stamped_pose.hpp>

namespace radar_extract::io {

/// @brief Reads a Boreas-benchmark odometry file (pyboreas submission format): one line
/// per pose, `timestamp_us` then the 12 values of a row-major 3x4 matrix, space separated.
/// The matrix is returned as stored; pyboreas reads it as `T_k_0` (maps the first frame
/// into frame k), i.e. the inverse of a `T_0_k` world pose.
/// @throws input_error naming `name`, the line and the field.
[[nodiscard]] inline trajectory read_boreas_benchmark_poses(std::istream& in,
                                                            const std::string& name) {
  detail::line_reader lines(in, name);
  std::string line;
  std::vector<std::string_view> fields;
  trajectory out;
  while (lines.next(line)) {
    if (detail::is_blank(line)) continue;
    detail::split_whitespace(line, fields);
    const std::string where = lines.where();
    detail::expect_fields(fields.size(), 13, where);
    const auto t = detail::parse_int64(fields[0], where, "timestamp_us");
    out.push_back({t, detail::parse_pose_3x4(fields, 1, where)});
  }
  return out;
}

/// Reads a Boreas-benchmark odometry file.
[[nodiscard]] inline trajectory read_boreas_benchmark_poses(const std::filesystem::path& path) {
  auto in = detail::open_text(path);
  return read_boreas_benchmark_poses(in, path.string());
}

/// Writes poses in the Boreas-benchmark layout (as given: pass `T_k_0` matrices).
inline void write_boreas_benchmark_poses(std::ostream& out, std::span<const stamped_pose> poses) {
  for (const auto& p : poses) {
    out << p.timestamp_us << ' ';
    detail::write_pose_3x4(out, p.pose, ' ');
    out << '\n';
  }
}

/// Writes a Boreas-benchmark odometry file.
inline void write_boreas_benchmark_poses(const std::filesystem::path& path,
                                         std::span<const stamped_pose> poses) {
  auto out = detail::create_text(path);
  write_boreas_benchmark_poses(out, poses);
  out.flush();
  detail::check_written(out, path.string());
}

}  // namespace radar_extract::io
