// SPDX-License-Identifier: BSD-3-Clause
#include <doctest/doctest.h>

#include <radar_extract/sim/road_network.hpp>

TEST_CASE("sim road_network: margin excludes the outer streets") {
  radar_extract::sim::road_network r;
  r.xs = {0, 50, 100, 150};
  r.ys = {0, 60, 120, 180};
  CHECK_FALSE(r.empty());
  CHECK(r.drivable(0, 0));
  r.drivable_margin = 1;
  CHECK_FALSE(r.drivable(0, 1));
  CHECK(r.drivable(1, 2));
  CHECK_FALSE(r.drivable(3, 2));
  CHECK(r.node(2, 1).x() == 100.0);
  r.drivable_margin = 2;
  CHECK(r.empty());
}
