// SPDX-License-Identifier: BSD-3-Clause
#include <array>
#include <memory>

#include <radar_extract/odometry/gp_interpolation.hpp>
#include <radar_extract/odometry/wnoa_prior.hpp>

#include "doctest_glog.hpp"

using namespace radar_extract::odometry;

namespace {

// Plain reference: e^T Q(dt)^-1 e with the full 6x6 Q built from its definition.
double mahalanobis(const double* e, double dt, const std::array<double, 3>& qc) {
  Eigen::Matrix<double, 6, 6> q = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    const double c = qc[static_cast<std::size_t>(i)];
    q(i, i) = dt * dt * dt / 3.0 * c;
    q(i, 3 + i) = q(3 + i, i) = dt * dt / 2.0 * c;
    q(3 + i, 3 + i) = dt * c;
  }
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> ev(e);
  return ev.dot(q.inverse() * ev);
}

}  // namespace

TEST_CASE("wnoa_prior: whitened residuals reproduce e^T Q^-1 e") {
  const std::array<double, 3> qc = {1.0, 1e-3, 1e-2};
  const double dt = 0.25;
  const wnoa_prior prior(dt, qc);
  const double p0[3] = {1.0, 2.0, 0.3}, v0[3] = {10.0, 0.2, 0.1};
  const double p1[3] = {3.4, 2.9, 0.33}, v1[3] = {11.0, -0.1, 0.2};
  double e[6], r[6];
  prior.error(p0, v0, p1, v1, e);
  REQUIRE(prior(p0, v0, p1, v1, r));
  double rr = 0.0;
  for (double x : r) rr += x * x;
  CHECK(rr == doctest::Approx(mahalanobis(e, dt, qc)).epsilon(1e-9));
  CHECK(rr > 0.0);
}

TEST_CASE("wnoa_prior: zero for constant-velocity motion, finite Jacobians at zero rotation") {
  const std::array<double, 3> qc = {1.0, 1e-4, 1e-2};
  const double dt = 0.25;
  const vec3<double> p0(0.0, 0.0, 0.0), v(8.0, 0.0, 0.0);
  const vec3<double> p1 = cv_extrapolate_pose<double>(p0, v, dt);
  std::unique_ptr<ceres::CostFunction> cost(wnoa_prior::make_cost(dt, qc));
  const double* params[4] = {p0.data(), v.data(), p1.data(), v.data()};
  double r[6];
  double j[4][18];
  double* jac[4] = {j[0], j[1], j[2], j[3]};
  REQUIRE(cost->Evaluate(params, r, jac));
  for (double x : r) CHECK(std::abs(x) < 1e-9);
  for (auto& block : j)
    for (double x : block) CHECK(std::isfinite(x));
  // The prior couples the knots: d r / d pose1 is not zero.
  double norm = 0.0;
  for (double x : j[2]) norm += x * x;
  CHECK(norm > 1.0);
}

TEST_CASE("wnoa_prior: bad parameters are input errors") {
  CHECK_THROWS_AS(wnoa_prior(0.0, {1.0, 1.0, 1.0}), radar_extract::input_error);
  CHECK_THROWS_AS(wnoa_prior(0.1, {1.0, -1.0, 1.0}), radar_extract::input_error);
}
