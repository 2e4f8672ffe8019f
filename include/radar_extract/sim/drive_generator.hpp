// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/parse_value.hpp>
#include <radar_extract/se2.hpp>
#include <radar_extract/sim/random.hpp>
#include <radar_extract/sim/road_network.hpp>
#include <radar_extract/sim/trajectory.hpp>

namespace radar_extract::sim {

/// Knobs of the generated drive.
struct drive_parameters {
  double length_m = 1000.0;     ///< stop once this far driven
  double cruise_min_mps = 8.0;  ///< cruise speed per street, drawn in [min, max]
  double cruise_max_mps = 14.0;
  double max_speed_mps = 15.0;
  double turn_speed_mps = 4.5;  ///< speed through a 90 degree turn
  double accel_mps2 = 1.5;
  double decel_mps2 = 2.5;
  double stop_probability = 0.25;  ///< stop at an intersection
  double stop_min_s = 1.0;
  double stop_max_s = 4.0;
  double turn_probability = 0.5;             ///< turn (left or right) at an intersection
  double step_s = 0.005;                     ///< integration step of the trajectory
  std::int64_t start_us = 1620000000000000;  ///< Unix time of the start, microseconds
};

/// The longest drive generate_drive produces, in seconds of driving (its control steps are
/// capped at this).
inline constexpr double max_drive_duration_s = 3600.0;

/// Generates a seeded drive that follows the streets of `roads` (right-hand lane, smooth
/// turns at intersections, accelerations, stops), using a pure-pursuit path follower.
[[nodiscard]] inline trajectory generate_drive(const road_network& roads, const drive_parameters& p,
                                               std::uint64_t seed) {
  if (roads.empty()) throw input_error("road_network", "needs at least 2x2 intersections");
  if (!(p.length_m > 0.0) || !(p.step_s > 0.0) || !(p.cruise_max_mps >= p.cruise_min_mps) ||
      !(p.cruise_min_mps > 0.0) || !(p.accel_mps2 > 0.0) || !(p.decel_mps2 > 0.0))
    throw input_error("drive_parameters",
                      "length, step, speeds and accelerations must be positive");
  // The route is planned for the whole length before driving: bound it by what an hour at the
  // top speed can drive, before allocating (a length of 1e12 m would exhaust memory).
  (void)check_real(p.length_m, "drive.length_m",
                   {.min = 0.0,
                    .max = p.max_speed_mps * max_drive_duration_s,
                    .min_open = true,
                    .max_reason = "a drive is at most one hour at max_speed_mps"});
  random_stream rng(hash_counters(seed, 0xD41BE));
  using v2 = Eigen::Vector2d;
  const auto nx = static_cast<int>(roads.xs.size());
  const auto ny = static_cast<int>(roads.ys.size());
  // Random walk over intersections without U-turns, long enough for the requested length.
  const int m = static_cast<int>(roads.drivable_margin);
  int ci = m + static_cast<int>(rng.below(static_cast<std::uint64_t>(nx - 2 * m)));
  int cj = m + static_cast<int>(rng.below(static_cast<std::uint64_t>(ny - 2 * m)));
  int di = 0, dj = 0;
  const auto valid = [&](int i, int j) { return roads.drivable(i, j); };
  {  // initial direction: any valid one
    const int dirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (int k = 0, r = static_cast<int>(rng.below(4)); k < 4; ++k) {
      const auto& d = dirs[(k + r) % 4];
      if (valid(ci + d[0], cj + d[1])) {
        di = d[0];
        dj = d[1];
        break;
      }
    }
  }
  struct waypoint {
    v2 position;
    bool stop;
  };
  std::vector<v2> nodes{roads.node(static_cast<std::size_t>(ci), static_cast<std::size_t>(cj))};
  std::vector<bool> stops{false};
  double planned = 0.0;
  while (planned < p.length_m * 1.3 + 200.0) {
    // Candidate moves: straight, left, right (no U-turn unless at a dead end).
    int opts[3][2] = {{di, dj}, {-dj, di}, {dj, -di}};
    int choice = rng.bernoulli(p.turn_probability) ? 1 + static_cast<int>(rng.below(2)) : 0;
    int tries = 0;
    while (!valid(ci + opts[choice][0], cj + opts[choice][1]) && tries < 3) {
      choice = (choice + 1) % 3;
      ++tries;
    }
    if (tries == 3) {
      di = -di;
      dj = -dj;
    } else {
      di = opts[choice][0];
      dj = opts[choice][1];
    }
    const v2 prev = nodes.back();
    ci += di;
    cj += dj;
    nodes.push_back(roads.node(static_cast<std::size_t>(ci), static_cast<std::size_t>(cj)));
    stops.push_back(rng.bernoulli(p.stop_probability));
    planned += (nodes.back() - prev).norm();
  }
  // Lane polyline: offset every node path segment to the right by the lane offset; corners
  // are where consecutive offset segments intersect.
  const double off = roads.lane_offset_m;
  std::vector<waypoint> path;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const v2 din =
        k > 0 ? (nodes[k] - nodes[k - 1]).normalized() : (nodes[1] - nodes[0]).normalized();
    const v2 dout = k + 1 < nodes.size() ? (nodes[k + 1] - nodes[k]).normalized() : din;
    const v2 rin(din.y(), -din.x());
    const v2 rout(dout.y(), -dout.x());
    v2 corner = nodes[k] + off * rout;
    if (std::abs(din.dot(dout)) < 0.5)
      corner = nodes[k] + off * (rin + rout);
    else if (din.dot(dout) < -0.5)
      corner = nodes[k];  // U-turn at a dead end
    path.push_back({corner, stops[k]});
  }
  // Pure pursuit along the polyline with a speed plan.
  if (path.size() < 2) throw input_error("road_network", "no drivable route");
  const v2 p0 = path.front().position;
  const v2 p1 = (path.begin() + 1)->position;
  const se2 start{p0.x(), p0.y(), std::atan2(p1.y() - p0.y(), p1.x() - p0.x())};
  se2 pose = start;
  std::vector<body_velocity> controls;
  std::size_t seg = 0;  // current segment path[seg] -> path[seg+1]
  double v = 0.0;
  double cruise = rng.uniform(p.cruise_min_mps, p.cruise_max_mps);
  double driven = 0.0;
  double wait = 0.0;
  bool waited_here = false;
  const double lookahead_min = 4.0;
  const std::size_t max_steps = static_cast<std::size_t>(max_drive_duration_s / p.step_s);
  while (driven < p.length_m && seg + 1 < path.size() && controls.size() < max_steps) {
    const v2 pos(pose.x, pose.y);
    const v2 a = path[seg].position;
    const v2 b = path[seg + 1].position;
    const v2 ab = b - a;
    const double len = ab.norm();
    const double along = std::clamp((pos - a).dot(ab) / len, 0.0, len);
    const double to_end = len - along;
    // Advance to the next segment when close to its end.
    if (to_end < std::max(1.0, 0.6 * v) && seg + 2 < path.size() &&
        !(path[seg + 1].stop && !waited_here)) {
      ++seg;
      waited_here = false;
      cruise = rng.uniform(p.cruise_min_mps, p.cruise_max_mps);
      continue;
    }
    // Speed plan: cruise, slow for the coming corner, stop if a stop is planned.
    const v2 next_dir =
        seg + 2 < path.size() ? (path[seg + 2].position - b).normalized() : ab / len;
    const double turn = std::acos(std::clamp(next_dir.dot(ab / len), -1.0, 1.0));
    double target = std::min(cruise, p.max_speed_mps);
    const double corner_speed = turn > 0.3 ? p.turn_speed_mps : target;
    const double end_speed = (path[seg + 1].stop && !waited_here) ? 0.0 : corner_speed;
    target = std::min(target, std::sqrt(end_speed * end_speed +
                                        2.0 * p.decel_mps2 * std::max(0.0, to_end - 1.0)));
    if (path[seg + 1].stop && !waited_here && to_end < 1.2 && v < 0.3) {
      if (wait <= 0.0) wait = rng.uniform(p.stop_min_s, p.stop_max_s);
      target = 0.0;
      wait -= p.step_s;
      if (wait <= 0.0) waited_here = true;
    }
    if (target > v)
      v = std::min(target, v + p.accel_mps2 * p.step_s);
    else
      v = std::max(target, v - p.decel_mps2 * 1.6 * p.step_s);
    // Steering: aim at a point `lookahead` ahead along the path.
    const double look = lookahead_min + 0.6 * v;
    v2 goal;
    if (along + look <= len || seg + 2 >= path.size()) {
      goal = a + std::min(along + look, len + look) * ab / len;
    } else {
      const v2 c = path[seg + 2].position - b;
      goal = b + std::min(along + look - len, c.norm()) * c.normalized();
    }
    const v2 rel = goal - pos;
    const double alpha = wrap_angle(std::atan2(rel.y(), rel.x()) - pose.theta);
    const double omega = v > 1e-6 ? 2.0 * v * std::sin(alpha) / std::max(rel.norm(), 1e-3) : 0.0;
    const body_velocity c{v, std::clamp(omega, -1.2, 1.2)};
    controls.push_back(c);
    pose = pose * trajectory::increment(c, p.step_s);
    driven += v * p.step_s;
  }
  return trajectory(start, p.start_us, p.step_s, std::move(controls));
}

}  // namespace radar_extract::sim
