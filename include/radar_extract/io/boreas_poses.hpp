// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <istream>
#include <numbers>
#include <optional>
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

/// Unit of the Boreas `GPSTime` column.
enum class gps_time_unit : std::uint8_t {
  microseconds,  ///< 16-digit values (and any value of at most 17 digits)
  nanoseconds,   ///< 19-digit values (18 digits or more)
};

/// @brief One row of a Boreas `applanix/<sensor>_poses.csv`: the Applanix solution at a
/// sensor timestamp. Positions in metres (UTM easting/northing, altitude), velocities in
/// m/s (ENU), angles in radians, angular velocities in rad/s (sensor frame, as listed).
struct boreas_pose_record {
  std::int64_t gps_time = 0;  ///< as stored, in `unit`
  gps_time_unit unit = gps_time_unit::microseconds;
  double easting = 0.0;
  double northing = 0.0;
  double altitude = 0.0;
  double vel_east = 0.0;
  double vel_north = 0.0;
  double vel_up = 0.0;
  double roll = 0.0;
  double pitch = 0.0;
  double heading = 0.0;
  double angvel_z = 0.0;
  double angvel_y = 0.0;
  double angvel_x = 0.0;

  /// The time in microseconds (nanoseconds are truncated, as the radar file names are).
  [[nodiscard]] std::int64_t timestamp_us() const noexcept {
    return unit == gps_time_unit::nanoseconds ? gps_time / 1000 : gps_time;
  }

  /// @brief `T_enu_sensor` exactly as pyboreas `get_transform` builds it: translation
  /// (easting, northing, altitude) and rotation `C = Rx'(roll) * Ry'(pitch) * Rz'(heading)`
  /// where `Rx'(a)` etc. are pyboreas' frame-rotation matrices (the transposes of the
  /// usual active rotations). The radar frame is z-down (roll near +-pi).
  [[nodiscard]] Eigen::Isometry3d pose() const noexcept {
    return make_pose(easting, northing, altitude, roll, pitch, heading);
  }

  /// @brief pyboreas' 2D ground truth (`convert_line_to_pose(dim=2)`): z = 0 and roll and
  /// pitch rounded to the nearest multiple of pi, so the pose is exactly planar (still
  /// z-down when roll rounds to +-pi).
  [[nodiscard]] Eigen::Isometry3d planar_pose() const noexcept {
    const double pi = std::numbers::pi;
    return make_pose(easting, northing, 0.0, std::round(roll / pi) * pi,
                     std::round(pitch / pi) * pi, heading);
  }

  /// The pose with its time: `planar = true` gives planar_pose().
  [[nodiscard]] stamped_pose to_stamped_pose(bool planar = false) const noexcept {
    return {timestamp_us(), planar ? planar_pose() : pose()};
  }

  /// pyboreas' rotation from roll, pitch and heading (see pose()).
  [[nodiscard]] static Eigen::Isometry3d make_pose(double x, double y, double z, double r, double p,
                                                   double h) noexcept {
    // pyboreas' roll(r), pitch(p), yaw(y) are transposed (passive) rotations.
    const Eigen::Matrix3d rr = Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Matrix3d rp = Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d ry = Eigen::AngleAxisd(h, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = rr.transpose() * rp.transpose() * ry.transpose();
    t.translation() = Eigen::Vector3d(x, y, z);
    return t;
  }

  friend bool operator==(const boreas_pose_record&, const boreas_pose_record&) = default;
};

/// The 13 columns of a Boreas pose file, in file order.
inline constexpr std::array<std::string_view, 13> boreas_pose_columns = {
    "GPSTime", "easting", "northing", "altitude", "vel_east", "vel_north", "vel_up",
    "roll",    "pitch",   "heading",  "angvel_z", "angvel_y", "angvel_x"};

namespace detail {

// Significant digits only, so the unit of a value does not depend on leading zeros and
// the writer's plain integer reads back in the same unit.
inline gps_time_unit gps_unit_of(std::string_view field) noexcept {
  std::size_t digits = 0;
  for (const char c : field) {
    if (c >= '1' && c <= '9')
      ++digits;
    else if (c == '0' && digits > 0)
      ++digits;
  }
  return digits >= 18 ? gps_time_unit::nanoseconds : gps_time_unit::microseconds;
}

}  // namespace detail

/// @brief Reads a Boreas pose CSV from a stream. With a header, columns are found by name
/// (extra columns are ignored); without one, the 13 standard columns are expected in order.
/// The GPSTime unit is detected from the digit count of the first row and must not change.
/// @throws input_error naming `name`, the line and the field for missing or non-numeric
/// fields, or a unit change.
[[nodiscard]] inline std::vector<boreas_pose_record> read_boreas_poses(std::istream& in,
                                                                       const std::string& name) {
  detail::line_reader lines(in, name);
  std::string line;
  std::vector<std::string_view> fields;
  std::array<std::size_t, 13> column{};
  for (std::size_t k = 0; k < column.size(); ++k) column[k] = k;
  std::size_t width = column.size();
  std::vector<boreas_pose_record> out;
  std::optional<gps_time_unit> unit;
  bool first_content = true;
  while (lines.next(line)) {
    if (detail::is_blank(line)) continue;
    detail::split_delimited(line, ',', fields);
    if (first_content) {
      first_content = false;
      const bool numeric = !fields[0].empty() && ((fields[0][0] >= '0' && fields[0][0] <= '9') ||
                                                  fields[0][0] == '-' || fields[0][0] == '+');
      if (!numeric) {
        for (std::size_t k = 0; k < boreas_pose_columns.size(); ++k) {
          std::size_t found = fields.size();
          for (std::size_t f = 0; f < fields.size(); ++f)
            if (fields[f] == boreas_pose_columns[k]) found = f;
          if (found == fields.size()) {
            throw input_error(lines.where(),
                              "header has no column '" + std::string(boreas_pose_columns[k]) + "'");
          }
          column[k] = found;
        }
        width = fields.size();
        continue;
      }
    }
    detail::expect_fields(fields.size(), width, lines.where());
    const std::string where = lines.where();
    boreas_pose_record r;
    const std::string_view time_field = fields[column[0]];
    r.gps_time = detail::parse_int64(time_field, where, boreas_pose_columns[0]);
    const auto row_unit = detail::gps_unit_of(time_field);
    if (!unit) unit = row_unit;
    if (*unit != row_unit)
      throw input_error(where, "field 'GPSTime' changes unit (digit count) within the file");
    r.unit = row_unit;
    double* const values[12] = {&r.easting,   &r.northing, &r.altitude, &r.vel_east,
                                &r.vel_north, &r.vel_up,   &r.roll,     &r.pitch,
                                &r.heading,   &r.angvel_z, &r.angvel_y, &r.angvel_x};
    for (std::size_t k = 0; k < 12; ++k)
      *values[k] = detail::parse_double(fields[column[k + 1]], where, boreas_pose_columns[k + 1]);
    out.push_back(r);
  }
  return out;
}

/// Reads a Boreas pose CSV file (see the stream overload).
[[nodiscard]] inline std::vector<boreas_pose_record> read_boreas_poses(
    const std::filesystem::path& path) {
  auto in = detail::open_text(path);
  return read_boreas_poses(in, path.string());
}

/// @brief Writes records as a Boreas pose CSV (header + 13 columns, GPSTime in each
/// record's own unit, shortest round-trip decimals), so read(write(x)) == x.
inline void write_boreas_poses(std::ostream& out, std::span<const boreas_pose_record> records) {
  for (std::size_t k = 0; k < boreas_pose_columns.size(); ++k)
    out << (k == 0 ? "" : ",") << boreas_pose_columns[k];
  out << '\n';
  for (const auto& r : records) {
    out << r.gps_time;
    for (const double v : {r.easting, r.northing, r.altitude, r.vel_east, r.vel_north, r.vel_up,
                           r.roll, r.pitch, r.heading, r.angvel_z, r.angvel_y, r.angvel_x})
      out << ',' << detail::format_double(v);
    out << '\n';
  }
}

/// Writes a Boreas pose CSV file.
inline void write_boreas_poses(const std::filesystem::path& path,
                               std::span<const boreas_pose_record> records) {
  auto out = detail::create_text(path);
  write_boreas_poses(out, records);
  out.flush();
  detail::check_written(out, path.string());
}

/// @brief A record for a pose given as SE(3) `T_enu_sensor` (the inverse of
/// boreas_pose_record::pose(), with zero velocities): for writing simulated or estimated
/// trajectories in the Boreas layout. Roll/pitch/heading follow pyboreas'
/// `rotToYawPitchRoll` on the rotation.
[[nodiscard]] inline boreas_pose_record boreas_record_from_pose(const stamped_pose& p) noexcept {
  boreas_pose_record r;
  r.gps_time = p.timestamp_us;
  r.unit = gps_time_unit::microseconds;
  r.easting = p.pose.translation().x();
  r.northing = p.pose.translation().y();
  r.altitude = p.pose.translation().z();
  // C = Rx(r)^T Ry(p)^T Rz(h)^T, so C^T = Rz(h) Ry(p) Rx(r): the usual ZYX Euler angles.
  const Eigen::Matrix3d m = p.pose.linear().transpose();
  const double cy = std::hypot(m(0, 0), m(1, 0));
  if (cy > 1e-12) {
    r.heading = std::atan2(m(1, 0), m(0, 0));
    r.pitch = std::atan2(-m(2, 0), cy);
    r.roll = std::atan2(m(2, 1), m(2, 2));
  } else {
    r.heading = std::atan2(-m(0, 1), m(1, 1));
    r.pitch = std::atan2(-m(2, 0), cy);
    r.roll = 0.0;
  }
  return r;
}

}  // namespace radar_extract::io
