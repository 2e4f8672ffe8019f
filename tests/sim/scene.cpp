// SPDX-License-Identifier: BSD-3-Clause
#include <limits>

#include <doctest/doctest.h>

#include <radar_extract/sim/scene.hpp>

using namespace radar_extract;

TEST_CASE("sim scene: polygons become closed walls") {
  sim::scene s;
  CHECK(s.empty());
  s.add_polygon({{0, 0}, {4, 0}, {4, 2}, {0, 2}}, -3.0, 0.1);
  REQUIRE(s.walls.size() == 4);
  CHECK(s.walls[3].b == s.walls[0].a);
  CHECK(s.walls[1].reflectivity_db == -3.0);
  CHECK_FALSE(s.empty());
  CHECK_NOTHROW(sim::validate(s));
}

TEST_CASE("sim scene: moving boxes travel back and forth along their path") {
  sim::box b;
  b.centre = {10, 0};
  b.travel = {20, 0};
  b.speed_mps = 5.0;
  CHECK(b.moving());
  CHECK(b.centre_at(0.0).x() == doctest::Approx(10.0));
  CHECK(b.centre_at(2.0).x() == doctest::Approx(20.0));
  CHECK(b.centre_at(4.0).x() == doctest::Approx(30.0));
  CHECK(b.centre_at(6.0).x() == doctest::Approx(20.0));
  CHECK(b.centre_at(8.0).x() == doctest::Approx(10.0));
  // The velocity is the derivative of the position (central differences away from the turns).
  for (const double t : {-5.3, -1.0, 0.7, 3.1, 5.9, 9.4}) {
    const Eigen::Vector2d numeric = (b.centre_at(t + 1e-4) - b.centre_at(t - 1e-4)) / 2e-4;
    CHECK((b.velocity_at(t) - numeric).norm() < 1e-6);
  }
  b.speed_mps = 0.0;
  CHECK(b.centre_at(3.0).x() == doctest::Approx(10.0));
  CHECK(b.velocity_at(3.0).norm() == 0.0);
}

TEST_CASE("sim scene: validate names the bad item") {
  sim::scene s;
  s.poles.push_back({{0, 0}, -1.0, 0.0});
  CHECK_THROWS_WITH_AS(sim::validate(s), doctest::Contains("scene.poles[0]"), input_error);
  s.poles.clear();
  s.walls.push_back({{0, std::numeric_limits<double>::quiet_NaN()}, {1, 1}});
  CHECK_THROWS_WITH_AS(sim::validate(s), doctest::Contains("scene.walls[0]"), input_error);
}
