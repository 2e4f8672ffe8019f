// SPDX-License-Identifier: BSD-3-Clause
#include <random>

#include <Eigen/LU>

#include <radar_extract/odometry/knot_prior.hpp>

#include "doctest_glog.hpp"

using namespace radar_extract;
using namespace radar_extract::odometry;

namespace {

// A random symmetric positive-definite n x n matrix.
template <int N>
Eigen::Matrix<double, N, N> random_spd(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix<double, N, N> a;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) a(i, j) = g(rng);
  return a * a.transpose() + 0.5 * Eigen::Matrix<double, N, N>::Identity();
}

}  // namespace

TEST_CASE("knot_prior: whitened residuals reproduce d^T info d, heading wrapped") {
  const knot_matrix info = random_spd<6>(7);
  const auto r = knot_prior::sqrt_information(info);
  REQUIRE(r.has_value());
  CHECK((r->transpose() * *r - info).norm() < 1e-9 * info.norm());
  const vec3<double> mean_pose(1.0, -2.0, 3.1), mean_vel(10.0, 0.1, -0.2);
  const knot_prior prior(mean_pose, mean_vel, *r);
  // The heading crosses +-pi: the difference must be the short way round.
  const double pose[3] = {1.2, -2.1, -3.1};
  const double vel[3] = {9.5, 0.0, 0.1};
  double res[6];
  REQUIRE(prior(pose, vel, res));
  Eigen::Matrix<double, 6, 1> d;
  d << 0.2, -0.1, 2.0 * std::numbers::pi - 6.2, -0.5, -0.1, 0.3;
  const double expected = d.transpose() * info * d;
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> rv(res);
  CHECK(rv.squaredNorm() == doctest::Approx(expected).epsilon(1e-9));
  knot_matrix bad = knot_matrix::Zero();
  CHECK_FALSE(knot_prior::sqrt_information(bad).has_value());
  bad(0, 0) = std::nan("");
  CHECK_FALSE(knot_prior::sqrt_information(bad).has_value());
  CHECK_THROWS_AS(knot_prior(mean_pose, mean_vel, bad), input_error);
}

TEST_CASE("knot_prior: the marginal equals the inverse of the marginal covariance") {
  for (unsigned seed : {1U, 2U, 3U}) {
    const Eigen::Matrix<double, 12, 12> h = random_spd<12>(seed);
    const auto m = knot_prior::marginal_information(h);
    REQUIRE(m.has_value());
    // Plain reference: invert the whole information, take knot 1's covariance, invert it.
    const Eigen::Matrix<double, 12, 12> cov = h.inverse();
    const knot_matrix ref = cov.bottomRightCorner<6, 6>().inverse();
    CHECK((*m - ref).norm() < 1e-8 * ref.norm());
    CHECK((*m - m->transpose()).norm() == 0.0);
  }
  // Knot 0 unconstrained: no marginal.
  Eigen::Matrix<double, 12, 12> singular = Eigen::Matrix<double, 12, 12>::Identity();
  singular.topLeftCorner<6, 6>().setZero();
  CHECK_FALSE(knot_prior::marginal_information(singular).has_value());
}
