// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <radar_extract/error.hpp>
#include <radar_extract/odometry/ct_icp/association_settings.hpp>
#include <radar_extract/odometry/ct_icp/azimuth_desmear.hpp>
#include <radar_extract/odometry/se2_lie.hpp>
#include <radar_extract/point_cloud.hpp>

namespace radar_extract::odometry::detail {

/// Row times farther than this from their scan's stamp are an input error.
inline constexpr std::int64_t max_point_offset_us = 10'000'000;
/// Scan stamps beyond +-2^62 us (146 000 years) are an input error: differences stay exact.
inline constexpr std::int64_t max_timestamp_us = std::int64_t{1} << 62;

/// Range-filtered points grouped by azimuth time.
struct prepared {
  std::vector<Eigen::Vector2d> q;        ///< sensor-frame points
  std::vector<Eigen::Vector2d> ray;      ///< unit rays (Doppler)
  std::vector<float> intensity;          ///< per point (map insertion order)
  std::vector<std::int64_t> group_t;     ///< per group: time
  std::vector<std::size_t> group_begin;  ///< per group: first point; size groups+1
  std::int64_t t_max = 0;                ///< latest point time (or the scan stamp, if later)
  std::int64_t t_min = 0;  ///< earliest point time (the scan stamp if there is no point)
};

/// @brief A scan's points within the range filter, sorted and grouped by azimuth time (one
/// time for all without motion compensation). Throws input_error for stamps out of range.
[[nodiscard]] inline prepared prepare(const point_cloud& cloud, const association_settings& assoc) {
  std::vector<const radar_point*> pts;
  pts.reserve(cloud.size());
  for (const auto& p : cloud) {
    const double r = std::hypot(p.x_m, p.y_m);
    if (!std::isfinite(r) || r < assoc.min_range_m || r > assoc.max_range_m || r <= 0.0) continue;
    pts.push_back(&p);
  }
  const std::int64_t t_scan = cloud.scan_timestamp_us;
  // A point's azimuth time must lie near its scan's stamp; checked before any arithmetic on
  // it (a row stamp of INT64_MAX would overflow) and before the state changes.
  if (t_scan < -max_timestamp_us || t_scan > max_timestamp_us)
    throw input_error("ct_icp::register_cloud: scan_timestamp_us",
                      std::to_string(t_scan) + " is outside the allowed range [" +
                          std::to_string(-max_timestamp_us) + ", " +
                          std::to_string(max_timestamp_us) + "] us");
  for (const radar_point* p : pts)
    if (p->timestamp_us < t_scan - max_point_offset_us ||
        p->timestamp_us > t_scan + max_point_offset_us)
      throw input_error("ct_icp::register_cloud: point timestamp_us",
                        "azimuth row " + std::to_string(p->azimuth_index) + " of the scan at " +
                            std::to_string(t_scan) + " us has time " +
                            std::to_string(p->timestamp_us) + " us, more than " +
                            std::to_string(max_point_offset_us / 1'000'000) +
                            " s from the scan's stamp");
  // Without motion compensation every point takes one time: the middle of the scan's
  // azimuth times, not the stamp (an Oxford stamp is the first azimuth, where knot k sits
  // locked, so a rigid scan placed there could not move the solution at all).
  std::int64_t t_rigid = t_scan;
  if (!assoc.motion_compensation && !pts.empty()) {
    const auto [lo, hi] =
        std::minmax_element(pts.begin(), pts.end(), [](const radar_point* a, const radar_point* b) {
          return a->timestamp_us < b->timestamp_us;
        });
    t_rigid = (*lo)->timestamp_us + ((*hi)->timestamp_us - (*lo)->timestamp_us) / 2;
  }
  // De-smeared points live here; `pts` then points into it.
  std::vector<radar_point> merged;
  if (assoc.desmear_azimuth) {
    merged = desmear_azimuth(pts, assoc.desmear_range_m,
                             assoc.desmear_span_deg * std::numbers::pi / 180.0);
    pts.clear();
    for (const radar_point& p : merged) pts.push_back(&p);
  }
  auto time_of = [&](const radar_point* p) {
    return assoc.motion_compensation ? p->timestamp_us : t_rigid;
  };
  std::stable_sort(pts.begin(), pts.end(), [&](const radar_point* a, const radar_point* b) {
    return time_of(a) < time_of(b);
  });
  prepared out;
  out.t_max = t_scan;
  out.t_min = pts.empty() ? t_scan : pts.front()->timestamp_us;
  out.q.reserve(pts.size());
  out.ray.reserve(pts.size());
  out.intensity.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d q(pts[i]->x_m, pts[i]->y_m);
    out.q.push_back(q);
    out.ray.push_back(q.normalized());
    out.intensity.push_back(pts[i]->intensity);
    const std::int64_t t = time_of(pts[i]);
    out.t_max = std::max(out.t_max, pts[i]->timestamp_us);
    out.t_min = std::min(out.t_min, pts[i]->timestamp_us);
    if (out.group_t.empty() || out.group_t.back() != t) {
      out.group_t.push_back(t);
      out.group_begin.push_back(i);
    }
  }
  out.group_begin.push_back(pts.size());
  return out;
}

/// The same points, all at one time (a rigid scan).
[[nodiscard]] inline prepared collapse(const prepared& p, std::int64_t t) {
  prepared out = p;
  out.group_t.assign(1, t);
  out.group_begin = {0, p.q.size()};
  return out;
}

/// The sensor-frame point after the Doppler range correction.
[[nodiscard]] inline Eigen::Vector2d corrected(const prepared& p, std::size_t i,
                                               const vec3<double>& vel, double doppler_beta) {
  if (doppler_beta == 0.0) return p.q[i];
  const double radial = p.ray[i].x() * vel[0] + p.ray[i].y() * vel[1];
  return p.q[i] + doppler_beta * radial * p.ray[i];
}

}  // namespace radar_extract::odometry::detail
