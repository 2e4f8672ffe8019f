// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>

#include <doctest/doctest.h>

#include <radar_extract/sim/urban_generator.hpp>

using namespace radar_extract;

TEST_CASE("sim urban_generator: seeded, furnished, nothing parked on the carriageway") {
  sim::urban_parameters p;
  p.blocks_x = 3;
  p.blocks_y = 2;
  const auto a = sim::generate_urban_scene(p, 11);
  const auto b = sim::generate_urban_scene(p, 11);
  const auto c = sim::generate_urban_scene(p, 12);
  REQUIRE(a.scene.walls.size() == b.scene.walls.size());
  CHECK(a.scene.walls.back().a == b.scene.walls.back().a);
  CHECK(a.scene.walls.size() != c.scene.walls.size());
  CHECK(a.roads.xs.size() == 6);  // 3 blocks + the outer ring, plus one
  CHECK(a.roads.ys.size() == 5);
  CHECK(a.roads.drivable_margin == 1);
  CHECK(a.scene.poles.size() > 10);
  CHECK(a.scene.clusters.size() > 3);
  std::size_t moving = 0;
  for (const auto& box : a.scene.boxes) {
    moving += box.moving() ? 1U : 0U;
    if (box.moving()) continue;
    // Parked cars sit at the kerb: at least (half width - 6 m) from every street centre line
    // they run along, never in the ego lane (within 3.5 m of a centre line).
    double best = 1e9;
    for (double x : a.roads.xs) best = std::min(best, std::abs(box.centre.x() - x));
    for (double y : a.roads.ys) best = std::min(best, std::abs(box.centre.y() - y));
    CHECK(best > 3.5);
  }
  CHECK(moving > 0);
  CHECK_NOTHROW(sim::validate(a.scene));
}

TEST_CASE("sim urban_generator: bad parameters throw") {
  sim::urban_parameters p;
  p.blocks_x = 0;
  CHECK_THROWS_WITH_AS((void)sim::generate_urban_scene(p, 1), doctest::Contains("blocks_x"),
                       input_error);
  p = {};
  p.street_half_max_m = 40.0;
  CHECK_THROWS_AS((void)sim::generate_urban_scene(p, 1), input_error);
}
