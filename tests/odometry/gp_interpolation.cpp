// SPDX-License-Identifier: BSD-3-Clause
#include <doctest/doctest.h>

#include <radar_extract/odometry/gp_interpolation.hpp>

using namespace radar_extract::odometry;

namespace {

// Plain reference: Psi = Q(tau) Phi(t1, tau)^T Q(dt)^-1, Lambda = Phi(tau, 0) - Psi Phi(dt, 0)
// for one axis with qc = 1, built from matrices.
Eigen::Matrix2d q_of(double t) {
  Eigen::Matrix2d q;
  q << t * t * t / 3.0, t * t / 2.0, t * t / 2.0, t;
  return q;
}
Eigen::Matrix2d phi(double t) {
  Eigen::Matrix2d m;
  m << 1.0, t, 0.0, 1.0;
  return m;
}

}  // namespace

TEST_CASE("gp_interpolation: closed-form weights equal the matrix formulas") {
  const double dt = 0.25;
  for (double tau : {0.01, 0.0625, 0.1, 0.125, 0.2, 0.249}) {
    const Eigen::Matrix2d psi = q_of(tau) * phi(dt - tau).transpose() * q_of(dt).inverse();
    const Eigen::Matrix2d lambda = phi(tau) - psi * phi(dt);
    const auto w = gp_weights::at(tau, dt);
    CHECK(w.psi11 == doctest::Approx(psi(0, 0)).epsilon(1e-9));
    CHECK(w.psi12 == doctest::Approx(psi(0, 1)).epsilon(1e-9));
    CHECK(w.psi21 == doctest::Approx(psi(1, 0)).epsilon(1e-9));
    CHECK(w.psi22 == doctest::Approx(psi(1, 1)).epsilon(1e-9));
    CHECK(w.lambda12 == doctest::Approx(lambda(0, 1)).epsilon(1e-9));
    CHECK(w.lambda22 == doctest::Approx(lambda(1, 1)).epsilon(1e-9));
  }
}

TEST_CASE("gp_interpolation: hits the knots and is exact for constant velocity") {
  const vec3<double> p0(3.0, -1.0, 0.4), v(12.0, 0.3, 0.5), v_other(10.0, -0.2, -0.3);
  const double dt = 0.25;
  const vec3<double> p1 = cv_extrapolate_pose<double>(p0, v, dt);
  for (double tau : {0.0, 0.05, 0.125, 0.2, 0.25}) {
    const auto w = gp_weights::at(tau, dt);
    const vec3<double> expected = cv_extrapolate_pose<double>(p0, v, tau);
    CHECK((gp_interpolate_pose<double>(p0, v, p1, v, w) - expected).norm() < 1e-12);
    CHECK((gp_interpolate_velocity<double>(p0, v, p1, v, w) - v).norm() < 1e-10);
  }
  // Endpoints hold for any knots.
  const vec3<double> p2(5.0, 2.0, 1.0);
  CHECK((gp_interpolate_pose<double>(p0, v, p2, v_other, gp_weights::at(0.0, dt)) - p0).norm() <
        1e-12);
  CHECK((gp_interpolate_pose<double>(p0, v, p2, v_other, gp_weights::at(dt, dt)) - p2).norm() <
        1e-12);
  CHECK((gp_interpolate_velocity<double>(p0, v, p2, v_other, gp_weights::at(0.0, dt)) - v).norm() <
        1e-10);
  CHECK((gp_interpolate_velocity<double>(p0, v, p2, v_other, gp_weights::at(dt, dt)) - v_other)
            .norm() < 1e-10);
}

TEST_CASE("gp_interpolation: velocity is the derivative of the interpolated pose") {
  const vec3<double> p0(0.0, 0.0, 0.1), v0(10.0, 0.1, 0.2), p1(2.4, 0.5, 0.2), v1(9.0, 0.0, 0.6);
  const double dt = 0.25, tau = 0.11, h = 1e-6;
  const vec3<double> a = gp_interpolate_pose<double>(p0, v0, p1, v1, gp_weights::at(tau - h, dt));
  const vec3<double> b = gp_interpolate_pose<double>(p0, v0, p1, v1, gp_weights::at(tau + h, dt));
  // Body twist: log(T(tau-h)^-1 T(tau+h)) / 2h.
  const vec3<double> numeric = se2_log<double>(se2_between<double>(a, b)) / (2 * h);
  CHECK(
      (gp_interpolate_velocity<double>(p0, v0, p1, v1, gp_weights::at(tau, dt)) - numeric).norm() <
      1e-5);
}
