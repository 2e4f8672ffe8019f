// SPDX-License-Identifier: BSD-3-Clause
#include <numbers>

#include <doctest/doctest.h>

#include <radar_extract/se2.hpp>

using radar_extract::se2;

TEST_CASE("se2: compose, inverse and act agree with 3x3 matrices") {
  const se2 a{1.0, -2.0, 0.7};
  const se2 b{-0.5, 3.0, -2.9};
  const Eigen::Matrix3d ab = a.matrix() * b.matrix();
  const se2 c = a * b;
  CHECK((c.matrix() - ab).norm() < 1e-12);
  const se2 identity = a * a.inverse();
  CHECK(identity.x == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(identity.y == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(identity.theta == doctest::Approx(0.0));
  const Eigen::Vector2d p(0.3, 4.0);
  const Eigen::Vector3d ph = a.matrix() * Eigen::Vector3d(p.x(), p.y(), 1.0);
  CHECK(((a * p) - ph.head<2>()).norm() < 1e-12);
}

TEST_CASE("se2: SE(3) round trip and projection with roll of pi (z-down frame)") {
  const se2 a{4.0, 1.0, -1.2};
  const se2 back = se2::from_se3(a.to_se3());
  CHECK(back.x == doctest::Approx(4.0));
  CHECK(back.theta == doctest::Approx(-1.2));
  Eigen::Isometry3d flipped = a.to_se3();
  flipped.linear() =
      flipped.linear() * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX());
  CHECK(se2::from_se3(flipped).theta == doctest::Approx(-1.2));
  CHECK(radar_extract::wrap_angle(3 * std::numbers::pi) == doctest::Approx(std::numbers::pi));
}
