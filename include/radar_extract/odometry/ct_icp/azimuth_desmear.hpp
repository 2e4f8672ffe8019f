// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include <radar_extract/point_cloud.hpp>

namespace radar_extract::odometry::detail {

/// @brief Merges the returns of one target smeared over neighbouring azimuths into one point
/// at the smear's centre. A target lights several azimuth rows (the beam is wider than the
/// row step) and the extractors group returns in range only, so a scan holds a short arc per
/// target; whichever single return the map keeps of it sits off the target's centre in the
/// sweep direction (docs/odometry.md, "The Oxford heading bias").
///
/// Chains a row's returns to those of the previous row (consecutive `azimuth_index`, range
/// within `range_tolerance_m` of the chain's mean range, nearest first) while the chain spans
/// at most `max_span_rad`; a longer arc (a wall seen along its length) is cut into pieces of
/// that span, each of which becomes its own point. A chain's point is at the mean range and
/// the mean bearing of its returns (polar, so an arc does not pull it inward), with the row
/// time of the return nearest that bearing and the chain's highest intensity. The rows wrap
/// at the sweep's end are not joined (they are a scan period apart in time).
/// @param pts the scan's points (any order); the result replaces them, in row order
[[nodiscard]] inline std::vector<radar_point> desmear_azimuth(
    const std::vector<const radar_point*>& pts, double range_tolerance_m, double max_span_rad) {
  std::vector<const radar_point*> sorted = pts;
  std::stable_sort(sorted.begin(), sorted.end(), [](const radar_point* a, const radar_point* b) {
    return a->azimuth_index < b->azimuth_index;
  });
  struct chain {
    std::vector<const radar_point*> members;
    double range_sum = 0.0;
    double first_bearing = 0.0;
    std::uint32_t last_row = 0;
    [[nodiscard]] double mean_range() const {
      return range_sum / static_cast<double>(members.size());
    }
  };
  auto bearing_of = [](const radar_point* p) { return std::atan2(p->y_m, p->x_m); };
  // Signed bearing difference b - a in (-pi, pi].
  auto bearing_diff = [](double a, double b) {
    return std::remainder(b - a, 2.0 * std::numbers::pi);
  };
  std::vector<chain> closed, open, next_open;
  for (std::size_t i = 0; i < sorted.size();) {
    const std::uint32_t row = sorted[i]->azimuth_index;
    std::size_t end = i;
    while (end < sorted.size() && sorted[end]->azimuth_index == row) ++end;
    // Chains that did not reach the previous row are finished.
    next_open.clear();
    for (auto& c : open) {
      if (c.last_row + 1 == row || c.last_row == row)
        next_open.push_back(std::move(c));
      else
        closed.push_back(std::move(c));
    }
    std::swap(open, next_open);
    const std::size_t continuing = open.size();
    for (std::size_t j = i; j < end; ++j) {
      const radar_point* p = sorted[j];
      const double r = std::hypot(p->x_m, p->y_m);
      const double b = bearing_of(p);
      chain* best = nullptr;
      double best_dr = range_tolerance_m;
      for (std::size_t k = 0; k < continuing; ++k) {
        chain& c = open[k];
        const double dr = std::abs(r - c.mean_range());
        if (dr <= best_dr && std::abs(bearing_diff(c.first_bearing, b)) <= max_span_rad) {
          best_dr = dr;
          best = &c;
        }
      }
      if (best == nullptr) {
        chain c;
        c.first_bearing = b;
        open.push_back(std::move(c));
        best = &open.back();
      }
      best->members.push_back(p);
      best->range_sum += r;
      best->last_row = row;
    }
    i = end;
  }
  for (auto& c : open) closed.push_back(std::move(c));

  std::vector<radar_point> out;
  out.reserve(closed.size());
  for (const chain& c : closed) {
    double offset_sum = 0.0;
    float intensity = c.members.front()->intensity;
    for (const radar_point* p : c.members) {
      offset_sum += bearing_diff(c.first_bearing, bearing_of(p));
      intensity = std::max(intensity, p->intensity);
    }
    const double n = static_cast<double>(c.members.size());
    const double offset = offset_sum / n;
    const double bearing = c.first_bearing + offset;
    const radar_point* nearest = c.members.front();
    double nearest_gap = std::abs(bearing_diff(c.first_bearing, bearing_of(nearest)) - offset);
    for (const radar_point* p : c.members) {
      const double gap = std::abs(bearing_diff(c.first_bearing, bearing_of(p)) - offset);
      if (gap < nearest_gap) {
        nearest_gap = gap;
        nearest = p;
      }
    }
    const double r = c.mean_range();
    radar_point m = *nearest;
    m.range_m = r;
    m.x_m = r * std::cos(bearing);
    m.y_m = r * std::sin(bearing);
    m.intensity = intensity;
    out.push_back(m);
  }
  std::stable_sort(out.begin(), out.end(), [](const radar_point& a, const radar_point& b) {
    return a.azimuth_index < b.azimuth_index;
  });
  return out;
}

}  // namespace radar_extract::odometry::detail
