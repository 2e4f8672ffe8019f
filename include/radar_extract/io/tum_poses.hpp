// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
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

/// @brief Reads a TUM trajectory: `timestamp x y z qx qy qz qw` per line (timestamp in
/// seconds, converted to microseconds), `#` comment lines and blank lines skipped. The
/// quaternion is normalised; a zero quaternion is an error.
/// @throws input_error naming `name`, the line and the field.
[[nodiscard]] inline trajectory read_tum_poses(std::istream& in, const std::string& name) {
  detail::line_reader lines(in, name);
  std::string line;
  std::vector<std::string_view> fields;
  trajectory out;
  constexpr std::string_view names[8] = {"timestamp", "x", "y", "z", "qx", "qy", "qz", "qw"};
  while (lines.next(line)) {
    detail::split_whitespace(line, fields);
    if (fields.empty() || fields[0][0] == '#') continue;
    const std::string where = lines.where();
    detail::expect_fields(fields.size(), 8, where);
    stamped_pose p;
    p.timestamp_us = detail::parse_seconds_to_us(fields[0], where);
    double v[7];
    for (std::size_t k = 0; k < 7; ++k)
      v[k] = detail::parse_double(fields[k + 1], where, names[k + 1]);
    Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    const double n = q.norm();
    if (!(n > 1e-9) || !std::isfinite(n)) throw input_error(where, "quaternion has zero length");
    q.coeffs() /= n;
    p.pose = Eigen::Isometry3d::Identity();
    p.pose.linear() = q.toRotationMatrix();
    p.pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    out.push_back(p);
  }
  return out;
}

/// Reads a TUM trajectory file.
[[nodiscard]] inline trajectory read_tum_poses(const std::filesystem::path& path) {
  auto in = detail::open_text(path);
  return read_tum_poses(in, path.string());
}

/// @brief Writes a TUM trajectory (timestamps as exact seconds with 6 decimals; the
/// quaternion with qw >= 0). Reading it back gives the same times and the same poses to
/// rounding.
inline void write_tum_poses(std::ostream& out, std::span<const stamped_pose> poses) {
  for (const auto& p : poses) {
    // Sign and magnitude, so "-1.500001" reads back as -1500001 us.
    const std::int64_t t = p.timestamp_us;
    const auto magnitude =
        t < 0 ? 0 - static_cast<std::uint64_t>(t) : static_cast<std::uint64_t>(t);
    std::string frac = std::to_string(magnitude % 1'000'000U);
    frac.insert(0, 6 - frac.size(), '0');
    Eigen::Quaterniond q(p.pose.linear());
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    const Eigen::Vector3d x = p.pose.translation();
    out << (t < 0 ? "-" : "") << magnitude / 1'000'000U << '.' << frac;
    for (const double v : {x.x(), x.y(), x.z(), q.x(), q.y(), q.z(), q.w()})
      out << ' ' << detail::format_double(v);
    out << '\n';
  }
}

/// Writes a TUM trajectory file.
inline void write_tum_poses(const std::filesystem::path& path,
                            std::span<const stamped_pose> poses) {
  auto out = detail::create_text(path);
  write_tum_poses(out, poses);
  out.flush();
  detail::check_written(out, path.string());
}

}  // namespace radar_extract::io
