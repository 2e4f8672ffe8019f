// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <string>

#include <doctest/doctest.h>

#include <radar_extract/sim/drive_generator.hpp>
#include <radar_extract/sim/urban_generator.hpp>

using namespace radar_extract;

TEST_CASE("sim drive_generator: drives stay in the streets with turns, stops and 0-15 m/s") {
  sim::urban_parameters up;
  up.blocks_x = 4;
  up.blocks_y = 4;
  const auto city = sim::generate_urban_scene(up, 3);
  sim::drive_parameters dp;
  dp.length_m = 1000.0;
  dp.stop_probability = 0.4;
  const auto t = sim::generate_drive(city.roads, dp, 3);
  CHECK(t.length_m() == doctest::Approx(1000.0).epsilon(0.01));
  double max_v = 0.0, min_v = 1e9, heading_change = 0.0;
  int stopped_steps = 0;
  for (double s = 0.0; s < t.duration_s(); s += 0.05) {
    const auto v = t.velocity_at(s);
    max_v = std::max(max_v, v.forward_mps);
    min_v = std::min(min_v, v.forward_mps);
    stopped_steps += v.forward_mps < 0.05 ? 1 : 0;
    heading_change += std::abs(v.yaw_rate_rps) * 0.05;
    // Inside a street: within the street's half width of some centre line, with 1.5 m spare.
    const se2 p = t.pose_at(s);
    bool inside = false;
    for (std::size_t i = 0; i < city.roads.xs.size(); ++i)
      inside = inside || std::abs(p.x - city.roads.xs[i]) < city.roads.half_width_x[i] - 1.5;
    for (std::size_t j = 0; j < city.roads.ys.size(); ++j)
      inside = inside || std::abs(p.y - city.roads.ys[j]) < city.roads.half_width_y[j] - 1.5;
    CHECK(inside);
  }
  CHECK(max_v <= 15.0);
  CHECK(max_v > 7.0);
  CHECK(min_v >= 0.0);
  CHECK(stopped_steps > 10);                       // at least one real stop
  CHECK(heading_change > std::numbers::pi / 2.0);  // at least one turn
  // Seeded.
  const auto t2 = sim::generate_drive(city.roads, dp, 3);
  CHECK(t2.pose_at(30.0).x == t.pose_at(30.0).x);
  const auto t3 = sim::generate_drive(city.roads, dp, 4);
  CHECK(t3.pose_at(30.0).x != t.pose_at(30.0).x);
}

TEST_CASE("sim drive_generator: bad input throws") {
  sim::road_network empty;
  CHECK_THROWS_AS((void)sim::generate_drive(empty, {}, 1), input_error);
  const auto city = sim::generate_urban_scene({}, 1);
  sim::drive_parameters dp;
  dp.accel_mps2 = 0.0;
  CHECK_THROWS_WITH_AS((void)sim::generate_drive(city.roads, dp, 1),
                       doctest::Contains("drive_parameters"), input_error);
}

TEST_CASE("sim drive_generator: a length no hour of driving reaches is refused before planning") {
  sim::urban_parameters up;
  up.blocks_x = 2;
  up.blocks_y = 2;
  const auto city = sim::generate_urban_scene(up, 1);
  sim::drive_parameters dp;
  dp.length_m = 1e12;  // planned in full this was ~1e10 route nodes: std::bad_alloc
  std::string message;
  try {
    (void)sim::generate_drive(city.roads, dp, 1);
  } catch (const input_error& e) {
    message = e.what();
  }
  // The bound is max_speed_mps (15 m/s) x 3600 s.
  CHECK(
      message.find("drive.length_m: '1000000000000' is above the upper bound 54000 (a drive is at "
                   "most one hour at max_speed_mps)") != std::string::npos);
  dp.length_m = 15.0 * sim::max_drive_duration_s;  // the bound itself is accepted
  dp.max_speed_mps = 15.0;
  CHECK_NOTHROW((void)sim::generate_drive(city.roads, dp, 1));
}
