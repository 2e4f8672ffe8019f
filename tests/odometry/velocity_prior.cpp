// SPDX-License-Identifier: BSD-3-Clause
#include <radar_extract/odometry/velocity_prior.hpp>

#include "doctest_glog.hpp"

using radar_extract::odometry::velocity_prior;

TEST_CASE("velocity_prior: residual is the whitened difference") {
  const velocity_prior p({1.0, 2.0, 3.0}, {0.5, 2.0, 0.1});
  const double v[3] = {2.0, 2.0, 2.0};
  double r[3];
  REQUIRE(p(v, r));
  CHECK(r[0] == doctest::Approx(2.0));
  CHECK(r[1] == doctest::Approx(0.0));
  CHECK(r[2] == doctest::Approx(-10.0));
  CHECK_THROWS_AS(velocity_prior({0, 0, 0}, {1.0, 0.0, 1.0}), radar_extract::input_error);
}
