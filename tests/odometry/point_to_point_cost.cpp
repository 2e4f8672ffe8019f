// SPDX-License-Identifier: BSD-3-Clause
#include <memory>

#include <radar_extract/odometry/point_to_point_cost.hpp>

#include "doctest_glog.hpp"

using namespace radar_extract::odometry;

TEST_CASE("point_to_point_cost: residuals use the interpolated pose, Jacobians finite") {
  const vec3<double> p0(0.0, 0.0, 0.0), v(10.0, 0.0, 0.0);
  const double dt = 0.25, tau = 0.1;
  const vec3<double> p1 = cv_extrapolate_pose<double>(p0, v, dt);
  const vec3<double> at = cv_extrapolate_pose<double>(p0, v, tau);
  // Map points exactly where the sensor-frame points land at time tau, one off by (0.3, -0.1).
  std::vector<point_match> m;
  for (const auto& q : {vec2<double>(5.0, 1.0), vec2<double>(-3.0, 7.0), vec2<double>(20, -4)}) {
    const vec2<double> w = se2_apply<double>(at, q.x(), q.y());
    m.push_back({q.x(), q.y(), w.x(), w.y(), 1.0});
  }
  m[2].mx += 0.3;
  m[2].my -= 0.1;
  m[2].sqrt_weight = 2.0;
  for (auto mode : {interpolation::gp, interpolation::constant_velocity}) {
    std::unique_ptr<ceres::CostFunction> cost(
        azimuth_points_cost::make_cost(window_time::at(tau, dt, mode), m));
    CHECK(cost->num_residuals() == 6);
    const double* params[4] = {p0.data(), v.data(), p1.data(), v.data()};
    double r[6], jp[18], j0[18], j1[18], j2[18];
    double* jac[4] = {jp, j0, j1, j2};
    REQUIRE(cost->Evaluate(params, r, jac));
    for (int i = 0; i < 4; ++i) CHECK(std::abs(r[i]) < 1e-12);
    CHECK(r[4] == doctest::Approx(0.6));
    CHECK(r[5] == doctest::Approx(-0.2));
    for (int i = 0; i < 18; ++i) {
      CHECK(std::isfinite(jp[i]));
      CHECK(std::isfinite(j0[i]));
      CHECK(std::isfinite(j1[i]));
      CHECK(std::isfinite(j2[i]));
    }
    // Moving knot k1 forward moves the point forward, so d r_x / d x1 < 0.
    CHECK(j1[0] < 0.0);
  }
}

TEST_CASE("point_to_point_cost: window_time classifies times") {
  CHECK(window_time::at(-0.01, 0.25, interpolation::gp).how == window_time::kind::from_older);
  CHECK(window_time::at(0.3, 0.25, interpolation::gp).how == window_time::kind::from_newer);
  CHECK(window_time::at(0.1, 0.25, interpolation::gp).how == window_time::kind::gp);
  const auto cv = window_time::at(0.1, 0.25, interpolation::constant_velocity);
  CHECK(cv.how == window_time::kind::from_newer);
  CHECK(cv.offset_s == doctest::Approx(-0.15));
}

TEST_CASE("point_to_point_cost: autodiff Jacobians match finite differences at zero rotation") {
  std::vector<point_match> m = {{5.0, 1.0, 7.0, 1.5, 1.0}, {-3.0, 7.0, -2.0, 6.0, 0.5}};
  for (double tau : {0.05, 0.2}) {
    std::unique_ptr<ceres::CostFunction> cost(
        azimuth_points_cost::make_cost(window_time::at(tau, 0.25, interpolation::gp), m));
    double x[4][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    const double* params[4] = {x[0], x[1], x[2], x[3]};
    double r[4], j[4][12];
    double* jac[4] = {j[0], j[1], j[2], j[3]};
    REQUIRE(cost->Evaluate(params, r, jac));
    const double h = 1e-6;
    for (int b = 0; b < 4; ++b)
      for (int k = 0; k < 3; ++k) {
        double rp[4], rm[4];
        x[b][k] = h;
        REQUIRE(cost->Evaluate(params, rp, nullptr));
        x[b][k] = -h;
        REQUIRE(cost->Evaluate(params, rm, nullptr));
        x[b][k] = 0.0;
        for (int i = 0; i < 4; ++i)
          CHECK(j[b][i * 3 + k] == doctest::Approx((rp[i] - rm[i]) / (2 * h)).epsilon(1e-5));
      }
  }
}
