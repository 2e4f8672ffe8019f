// SPDX-License-Identifier: BSD-3-Clause
#include <numbers>

#include <doctest/doctest.h>

#include <radar_extract/point_cloud.hpp>

TEST_CASE("point_cloud: make_point follows the documented frame") {
  const auto p = radar_extract::make_point(10.0, std::numbers::pi / 2, 123, 7, 80.0F);
  CHECK(p.x_m == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(p.y_m == doctest::Approx(10.0));
  CHECK(p.timestamp_us == 123);
  CHECK(p.azimuth_index == 7);
  radar_extract::point_cloud cloud;
  cloud.push_back(p);
  CHECK(cloud.size() == 1);
  CHECK(cloud[0] == p);
}
