// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <random>

#include <ceres/jet.h>
#include <doctest/doctest.h>

#include <radar_extract/odometry/se2_lie.hpp>

using namespace radar_extract::odometry;

namespace {

// Plain reference: exp via the 3x3 matrix exponential series, so the closed forms are checked
// against something independent.
Eigen::Matrix3d hat(const vec3<double>& xi) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m << 0.0, -xi[2], xi[0], xi[2], 0.0, xi[1], 0.0, 0.0, 0.0;
  return m;
}
Eigen::Matrix3d exp_series(const vec3<double>& xi) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Identity(), term = Eigen::Matrix3d::Identity();
  for (int k = 1; k < 40; ++k) {
    term = term * hat(xi) / k;
    sum += term;
  }
  return sum;
}
Eigen::Matrix3d matrix_of(const vec3<double>& p) {
  Eigen::Matrix3d m;
  m << std::cos(p[2]), -std::sin(p[2]), p[0], std::sin(p[2]), std::cos(p[2]), p[1], 0, 0, 1;
  return m;
}

std::vector<vec3<double>> samples() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<vec3<double>> out = {vec3<double>(1.0, -2.0, 0.0), vec3<double>(0.5, 0.3, 1e-9),
                                   vec3<double>(2.0, 1.0, 9.99e-3), vec3<double>(2.0, 1.0, 1.01e-2),
                                   vec3<double>(-1.0, 4.0, 3.0)};
  for (int i = 0; i < 20; ++i) out.emplace_back(u(rng), u(rng), u(rng));
  return out;
}

}  // namespace

TEST_CASE("se2_lie: exp matches the matrix exponential, log inverts it") {
  for (const auto& xi : samples()) {
    const vec3<double> p = se2_exp<double>(xi);
    CHECK((matrix_of(p) - exp_series(xi)).norm() < 1e-10);
    CHECK((se2_log<double>(p) - xi).norm() < 1e-10);
  }
}

TEST_CASE("se2_lie: compose, inverse and between agree with matrices") {
  const vec3<double> a(1.0, 2.0, 0.7), b(-0.5, 3.0, -2.0);
  CHECK((matrix_of(se2_compose<double>(a, b)) - matrix_of(a) * matrix_of(b)).norm() < 1e-12);
  CHECK((matrix_of(se2_inverse<double>(a)) - matrix_of(a).inverse()).norm() < 1e-12);
  CHECK((matrix_of(se2_between<double>(a, b)) - matrix_of(a).inverse() * matrix_of(b)).norm() <
        1e-12);
  const vec2<double> q = se2_apply<double>(a, 3.0, -1.0);
  const Eigen::Vector3d r = matrix_of(a) * Eigen::Vector3d(3.0, -1.0, 1.0);
  CHECK((q - r.head<2>()).norm() < 1e-12);
}

TEST_CASE("se2_lie: left and right Jacobians match finite differences") {
  const double h = 1e-6;
  for (const auto& xi : samples()) {
    Eigen::Matrix3d jl_num, jr_num;
    for (int k = 0; k < 3; ++k) {
      vec3<double> d = vec3<double>::Zero();
      d[k] = h;
      // exp(xi + d) = exp(J_l d) exp(xi)  and  exp(xi + d) = exp(xi) exp(J_r d)
      const vec3<double> plus = se2_exp<double>(vec3<double>(xi + d));
      const vec3<double> minus = se2_exp<double>(vec3<double>(xi - d));
      const vec3<double> base = se2_exp<double>(xi);
      jl_num.col(k) = (se2_log<double>(se2_compose<double>(plus, se2_inverse<double>(base))) -
                       se2_log<double>(se2_compose<double>(minus, se2_inverse<double>(base)))) /
                      (2 * h);
      jr_num.col(k) = (se2_log<double>(se2_between<double>(base, plus)) -
                       se2_log<double>(se2_between<double>(base, minus))) /
                      (2 * h);
    }
    CHECK((se2_left_jacobian<double>(xi) - jl_num).norm() < 1e-6);
    CHECK((se2_right_jacobian<double>(xi) - jr_num).norm() < 1e-6);
    CHECK((se2_left_jacobian_inverse<double>(xi) * se2_left_jacobian<double>(xi) -
           Eigen::Matrix3d::Identity())
              .norm() < 1e-10);
    CHECK((se2_right_jacobian_inverse<double>(xi) * se2_right_jacobian<double>(xi) -
           Eigen::Matrix3d::Identity())
              .norm() < 1e-10);
  }
}

TEST_CASE("se2_lie: small-angle branch is continuous at the switch") {
  const vec3<double> below(1.3, -0.4, 0.999999e-2), above(1.3, -0.4, 1.000001e-2);
  CHECK((se2_exp<double>(below) - se2_exp<double>(above)).norm() < 1e-7);
  CHECK(
      (se2_left_jacobian_inverse<double>(below) - se2_left_jacobian_inverse<double>(above)).norm() <
      1e-7);
}

TEST_CASE("se2_lie: autodiff derivatives are finite and correct at zero rotation") {
  using jet = ceres::Jet<double, 3>;
  const vec3<jet> xi(jet(0.8, 0), jet(-0.3, 1), jet(0.0, 2));
  const vec3<jet> p = se2_exp<jet>(xi);
  const vec3<jet> back = se2_log<jet>(p);
  const mat3<jet> jinv = se2_right_jacobian_inverse<jet>(xi);
  for (int i = 0; i < 3; ++i) {
    CHECK(std::isfinite(p[i].a));
    CHECK(p[i].v.allFinite());
    CHECK(back[i].v.allFinite());
    // log(exp(xi)) = xi, so its derivative is the identity.
    for (int k = 0; k < 3; ++k) CHECK(back[i].v[k] == doctest::Approx(i == k ? 1.0 : 0.0));
    for (int k = 0; k < 3; ++k) CHECK(jinv(i, k).v.allFinite());
  }
  // d exp / d theta at theta = 0 for rho = (0.8, -0.3): t = rho + theta/2 S rho.
  CHECK(p[0].v[2] == doctest::Approx(0.15));
  CHECK(p[1].v[2] == doctest::Approx(0.4));
}
