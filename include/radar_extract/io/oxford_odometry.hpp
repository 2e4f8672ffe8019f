// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <istream>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include <radar_extract/error.hpp>
#include <radar_extract/io/detail/text_fields.hpp>
#include <radar_extract/stamped_pose.hpp>

namespace radar_extract::io {

/// @brief One row of Oxford Radar RobotCar `gt/radar_odometry.csv`: the relative motion
/// between two consecutive radar scans.
///
/// Direction (Oxford SDK `interpolate_ro_poses`: `abs_source = abs_destination * rel`):
/// `relative()` is `T_destination_source`, the pose of the *source* scan expressed in the
/// frame of the *destination* scan; the source is the later scan. So x = +2.4 m means the
/// later scan is 2.4 m ahead of the earlier one.
struct oxford_odometry_record {
  std::int64_t source_timestamp = 0;       ///< INS-style time of the source (not the scan)
  std::int64_t destination_timestamp = 0;  ///< INS-style time of the destination
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
  std::int64_t source_radar_timestamp = 0;       ///< the later scan (file name)
  std::int64_t destination_radar_timestamp = 0;  ///< the earlier scan (file name)

  /// `T_destination_source`, built as the SDK's `build_se3_transform`:
  /// R = Rz(yaw) * Ry(pitch) * Rx(roll).
  [[nodiscard]] Eigen::Isometry3d relative() const noexcept {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    t.translation() = Eigen::Vector3d(x, y, z);
    return t;
  }

  friend bool operator==(const oxford_odometry_record&, const oxford_odometry_record&) = default;
};

/// The columns of the Oxford radar odometry file, in file order.
inline constexpr std::array<std::string_view, 10> oxford_odometry_columns = {
    "source_timestamp",       "destination_timestamp",      "x", "y", "z", "roll", "pitch", "yaw",
    "source_radar_timestamp", "destination_radar_timestamp"};

/// @brief Reads Oxford `radar_odometry.csv` from a stream (header required, columns found
/// by name). @throws input_error naming `name`, the line and the field on bad rows.
[[nodiscard]] inline std::vector<oxford_odometry_record> read_oxford_odometry(
    std::istream& in, const std::string& name) {
  detail::line_reader lines(in, name);
  std::string line;
  std::vector<std::string_view> fields;
  std::array<std::size_t, 10> column{};
  std::size_t width = 0;
  std::vector<oxford_odometry_record> out;
  while (lines.next(line)) {
    if (detail::is_blank(line)) continue;
    detail::split_delimited(line, ',', fields);
    if (width == 0) {
      for (std::size_t k = 0; k < column.size(); ++k) {
        std::size_t found = fields.size();
        for (std::size_t f = 0; f < fields.size(); ++f)
          if (fields[f] == oxford_odometry_columns[k]) found = f;
        if (found == fields.size()) {
          throw input_error(lines.where(), "header has no column '" +
                                               std::string(oxford_odometry_columns[k]) + "'");
        }
        column[k] = found;
      }
      width = fields.size();
      continue;
    }
    detail::expect_fields(fields.size(), width, lines.where());
    const std::string where = lines.where();
    const auto& names = oxford_odometry_columns;
    oxford_odometry_record r;
    r.source_timestamp = detail::parse_int64(fields[column[0]], where, names[0]);
    r.destination_timestamp = detail::parse_int64(fields[column[1]], where, names[1]);
    r.x = detail::parse_double(fields[column[2]], where, names[2]);
    r.y = detail::parse_double(fields[column[3]], where, names[3]);
    r.z = detail::parse_double(fields[column[4]], where, names[4]);
    r.roll = detail::parse_double(fields[column[5]], where, names[5]);
    r.pitch = detail::parse_double(fields[column[6]], where, names[6]);
    r.yaw = detail::parse_double(fields[column[7]], where, names[7]);
    r.source_radar_timestamp = detail::parse_int64(fields[column[8]], where, names[8]);
    r.destination_radar_timestamp = detail::parse_int64(fields[column[9]], where, names[9]);
    out.push_back(r);
  }
  if (width == 0) throw input_error(name, "empty file (no header)");
  return out;
}

/// Reads an Oxford `radar_odometry.csv` file.
[[nodiscard]] inline std::vector<oxford_odometry_record> read_oxford_odometry(
    const std::filesystem::path& path) {
  auto in = detail::open_text(path);
  return read_oxford_odometry(in, path.string());
}

/// Writes records in the Oxford layout (header + 10 columns), so read(write(x)) == x.
inline void write_oxford_odometry(std::ostream& out,
                                  std::span<const oxford_odometry_record> records) {
  for (std::size_t k = 0; k < oxford_odometry_columns.size(); ++k)
    out << (k == 0 ? "" : ",") << oxford_odometry_columns[k];
  out << '\n';
  for (const auto& r : records) {
    out << r.source_timestamp << ',' << r.destination_timestamp;
    for (const double v : {r.x, r.y, r.z, r.roll, r.pitch, r.yaw})
      out << ',' << detail::format_double(v);
    out << ',' << r.source_radar_timestamp << ',' << r.destination_radar_timestamp << '\n';
  }
}

/// Writes an Oxford `radar_odometry.csv` file.
inline void write_oxford_odometry(const std::filesystem::path& path,
                                  std::span<const oxford_odometry_record> records) {
  auto out = detail::create_text(path);
  write_oxford_odometry(out, records);
  out.flush();
  detail::check_written(out, path.string());
}

/// @brief The frame-to-frame transforms `T_{k-1,k}` (scan k in scan k-1's frame) for
/// consecutive scans, joined on the `*_radar_timestamp` columns.
/// @throws input_error naming `name` if a consecutive pair has no row.
[[nodiscard]] inline std::vector<Eigen::Isometry3d> oxford_relative_poses(
    std::span<const oxford_odometry_record> records, std::span<const std::int64_t> scan_times,
    const std::string& name = "radar_odometry.csv") {
  std::unordered_map<std::int64_t, const oxford_odometry_record*> by_source;
  by_source.reserve(records.size());
  for (const auto& r : records) by_source[r.source_radar_timestamp] = &r;
  std::vector<Eigen::Isometry3d> out;
  if (scan_times.size() < 2) return out;
  out.reserve(scan_times.size() - 1);
  for (std::size_t k = 1; k < scan_times.size(); ++k) {
    const auto it = by_source.find(scan_times[k]);
    if (it == by_source.end() || it->second->destination_radar_timestamp != scan_times[k - 1]) {
      throw input_error(name, "no ground-truth row from scan " + std::to_string(scan_times[k - 1]) +
                                  " to scan " + std::to_string(scan_times[k]));
    }
    out.push_back(it->second->relative());
  }
  return out;
}

/// @brief Absolute poses `T_first_k` of the scans (the first scan's frame is the world),
/// chained as the Oxford SDK does: `T_first_k = T_first_{k-1} * T_{k-1,k}`.
[[nodiscard]] inline trajectory chain_oxford_odometry(
    std::span<const oxford_odometry_record> records, std::span<const std::int64_t> scan_times,
    const std::string& name = "radar_odometry.csv") {
  const auto rel = oxford_relative_poses(records, scan_times, name);
  trajectory out;
  out.reserve(scan_times.size());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (std::size_t k = 0; k < scan_times.size(); ++k) {
    if (k > 0) pose = pose * rel[k - 1];
    out.push_back({scan_times[k], pose});
  }
  return out;
}

}  // namespace radar_extract::io
