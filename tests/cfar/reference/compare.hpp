// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include <doctest/doctest.h>

#include <radar_extract/point_cloud.hpp>

namespace radar_extract::test {

/// Number of points that differ (count mismatch counts as the difference in size plus
/// any mismatched pair): same azimuth index, angle and timestamp, range within tol.
inline std::size_t cloud_mismatches(point_cloud a, point_cloud b, double tol = 1e-4) {
  const auto order = [](const radar_point& p, const radar_point& q) {
    return std::tie(p.azimuth_index, p.range_m) < std::tie(q.azimuth_index, q.range_m);
  };
  std::sort(a.points.begin(), a.points.end(), order);
  std::sort(b.points.begin(), b.points.end(), order);
  std::size_t bad = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = a[i];
    const auto& q = b[i];
    if (p.azimuth_index != q.azimuth_index || p.azimuth_rad != q.azimuth_rad ||
        p.timestamp_us != q.timestamp_us || std::abs(p.range_m - q.range_m) > tol)
      ++bad;
  }
  return bad;
}

}  // namespace radar_extract::test
