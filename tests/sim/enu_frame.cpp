// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>

#include <doctest/doctest.h>

#include <radar_extract/sim/enu_frame.hpp>

using namespace radar_extract;

TEST_CASE("sim enu_frame: z-down radar in a z-up ENU world, relative motion kept") {
  const se2 a{3.0, 4.0, 0.3}, b{5.0, 1.0, -0.8};
  const Eigen::Isometry3d ea = sim::to_enu_pose(a), eb = sim::to_enu_pose(b);
  CHECK(ea.linear().determinant() == doctest::Approx(1.0));
  CHECK(ea.translation().y() == doctest::Approx(-4.0));
  // The sensor z axis points down in ENU.
  CHECK(ea.linear()(2, 2) == doctest::Approx(-1.0));
  const se2 rel = se2::from_se3(ea.inverse() * eb);
  const se2 want = a.inverse() * b;
  CHECK(rel.x == doctest::Approx(want.x));
  CHECK(rel.y == doctest::Approx(want.y));
  CHECK(rel.theta == doctest::Approx(want.theta));
  const Eigen::Vector2d v = sim::to_enu_velocity(a, {2.0, 0.0});
  CHECK(v.x() == doctest::Approx(2.0 * std::cos(0.3)));
  CHECK(v.y() == doctest::Approx(-2.0 * std::sin(0.3)));
}
