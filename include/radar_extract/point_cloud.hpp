// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace radar_extract {

/// @brief One extracted point, in the sensor frame of its scan.
/// Frame: x = range * cos(azimuth), y = range * sin(azimuth), the Boreas radar frame
/// (z down, azimuth clockwise seen from above). For a z-up frame negate y and the azimuth.
struct radar_point {
  double range_m = 0.0;      ///< `bin * resolution + offset`, bin possibly fractional
  double azimuth_rad = 0.0;  ///< the azimuth's encoder angle
  double x_m = 0.0;
  double y_m = 0.0;
  std::int64_t timestamp_us = 0;    ///< the timestamp of the point's azimuth
  std::uint32_t azimuth_index = 0;  ///< the row of the polar scan
  float intensity = 0.0F;           ///< sample value on the byte scale (extractor documents which)

  friend bool operator==(const radar_point&, const radar_point&) = default;
};

/// @brief The points of one azimuth: its encoder angle's cosine and sine taken once, for an
/// extractor that emits several points per row. `at` gives exactly make_point's point
/// (x = range * cos(azimuth), y = range * sin(azimuth), the same cosine and sine).
struct azimuth_points {
  double azimuth_rad;
  double cos_azimuth;
  double sin_azimuth;
  std::int64_t timestamp_us;
  std::uint32_t azimuth_index;

  azimuth_points(double azimuth, std::int64_t timestamp, std::uint32_t index) noexcept
      : azimuth_rad(azimuth),
        cos_azimuth(std::cos(azimuth)),
        sin_azimuth(std::sin(azimuth)),
        timestamp_us(timestamp),
        azimuth_index(index) {}

  /// The point of this azimuth at `range_m`.
  [[nodiscard]] radar_point at(double range_m, float intensity) const noexcept {
    return {range_m,       azimuth_rad, range_m * cos_azimuth, range_m * sin_azimuth, timestamp_us,
            azimuth_index, intensity};
  }
};

/// Builds a point from polar coordinates, filling x and y.
[[nodiscard]] inline radar_point make_point(double range_m, double azimuth_rad,
                                            std::int64_t timestamp_us, std::uint32_t azimuth_index,
                                            float intensity) noexcept {
  return azimuth_points(azimuth_rad, timestamp_us, azimuth_index).at(range_m, intensity);
}

/// @brief The points extracted from one scan. Extractors append to it, so a caller can
/// reuse one cloud across scans without reallocating.
struct point_cloud {
  std::vector<radar_point> points;
  std::int64_t scan_timestamp_us = 0;  ///< the timestamp of the scan the points came from

  [[nodiscard]] std::size_t size() const noexcept { return points.size(); }
  [[nodiscard]] bool empty() const noexcept { return points.empty(); }
  void clear() noexcept { points.clear(); }
  void reserve(std::size_t n) { points.reserve(n); }
  void push_back(const radar_point& p) { points.push_back(p); }
  [[nodiscard]] auto begin() noexcept { return points.begin(); }
  [[nodiscard]] auto end() noexcept { return points.end(); }
  [[nodiscard]] auto begin() const noexcept { return points.begin(); }
  [[nodiscard]] auto end() const noexcept { return points.end(); }
  [[nodiscard]] const radar_point& operator[](std::size_t i) const noexcept { return points[i]; }
  [[nodiscard]] radar_point& operator[](std::size_t i) noexcept { return points[i]; }
};

}  // namespace radar_extract
