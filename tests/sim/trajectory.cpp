// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include <radar_extract/sim/trajectory.hpp>

using namespace radar_extract;

TEST_CASE("sim trajectory: constant turn is an exact circle") {
  const double v = 10.0, w = 0.5;
  const sim::trajectory t({0, 0, 0}, 0, 0.01, std::vector<sim::body_velocity>(1000, {v, w}));
  CHECK(t.duration_s() == doctest::Approx(10.0));
  for (double s : {0.0, 1.234, 5.0, 9.99}) {
    const se2 p = t.pose_at(s);
    CHECK(p.x == doctest::Approx(v / w * std::sin(w * s)).epsilon(1e-9));
    CHECK(p.y == doctest::Approx(v / w * (1.0 - std::cos(w * s))).epsilon(1e-9));
    CHECK(std::abs(wrap_angle(p.theta - w * s)) < 1e-9);
  }
  CHECK(t.length_m() == doctest::Approx(100.0));
}

TEST_CASE("sim trajectory: pose derivative equals the body velocity and pose is continuous") {
  std::vector<sim::body_velocity> c;
  for (int k = 0; k < 400; ++k)
    c.push_back({5.0 + 3.0 * std::sin(k * 0.02), 0.4 * std::cos(k * 0.03)});
  const sim::trajectory t({3, -2, 0.7}, 1000000, 0.005, c);
  for (double s : {0.0113, 0.5021, 1.2507, 1.9}) {
    const double h = 1e-4;  // inside one step
    const se2 a = t.pose_at(s), b = t.pose_at(s + h);
    const se2 rel = a.inverse() * b;
    const auto vel = t.velocity_at(s);
    CHECK(rel.x / h == doctest::Approx(vel.forward_mps).epsilon(1e-4));
    CHECK(std::abs(rel.y / h) < 1e-3);
    CHECK(rel.theta / h == doctest::Approx(vel.yaw_rate_rps).epsilon(1e-4));
  }
  // Continuity across a step boundary.
  const se2 l = t.pose_at(0.5 - 1e-9), r = t.pose_at(0.5 + 1e-9);
  CHECK(std::hypot(l.x - r.x, l.y - r.y) < 1e-6);
  CHECK(t.pose_at_us(1000000).x == doctest::Approx(3.0));
  CHECK(t.seconds_of(1500000) == doctest::Approx(0.5));
}

TEST_CASE("sim trajectory: bad input throws input_error") {
  CHECK_THROWS_AS(sim::trajectory({}, 0, 0.0, {{1, 0}}), input_error);
  CHECK_THROWS_AS(sim::trajectory({}, 0, 0.01, {}), input_error);
  CHECK_THROWS_WITH_AS(sim::trajectory({}, 0, 0.01, {{1, 0}, {std::nan(""), 0}}),
                       doctest::Contains("controls[1]"), input_error);
}
