// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <radar_extract/odometry/normal_equations_cost.hpp>
#include <radar_extract/odometry/scan_points_cost.hpp>

#include "doctest_glog.hpp"

using namespace radar_extract::odometry;

namespace {

using mat12 = Eigen::Matrix<double, 12, 12>;
using vec12 = Eigen::Matrix<double, 12, 1>;

// A scan cost with `per_azimuth` matches on each of 40 azimuths spread over the window;
// `whitened`: each match with its own square-root information L (the beam model's form).
std::unique_ptr<scan_points_cost> scan_cost(int per_azimuth, bool whitened = false) {
  auto cost = std::make_unique<scan_points_cost>();
  const double dt = 0.25;
  int seed = 0;
  for (int a = 0; a < 40; ++a) {
    std::vector<point_match> m;
    for (int i = 0; i < per_azimuth; ++i, ++seed) {
      const double r = 5.0 + 0.7 * seed, b = 0.157 * a + 0.01 * i;
      m.push_back({r * std::cos(b), r * std::sin(b), r * std::cos(b) + 2.9 + 0.05 * std::sin(seed),
                   r * std::sin(b) - 0.8 + 0.05 * std::cos(3.0 * seed), 0.6 + 0.01 * (seed % 7)});
      if (whitened) {
        m.back().lxx = 1.3 + 0.2 * std::sin(seed);
        m.back().lxy = 0.4 * std::cos(seed);
        m.back().lyy = 0.3 + 0.1 * (seed % 3);
      }
    }
    cost->add_azimuth(window_time::at(dt * (a + 0.5) / 40.0, dt, interpolation::gp), m);
  }
  return cost;
}

// The full residuals and Jacobian J (2N x 12) of the plain cost: the reference.
void full(const scan_points_cost& c, double const* const* x, Eigen::VectorXd& r,
          Eigen::MatrixXd& j) {
  const int n = c.num_residuals();
  r.resize(n);
  std::vector<std::vector<double>> jb(4, std::vector<double>(static_cast<std::size_t>(3 * n)));
  double* jac[4] = {jb[0].data(), jb[1].data(), jb[2].data(), jb[3].data()};
  REQUIRE(c.Evaluate(x, r.data(), jac));
  j.resize(n, 12);
  for (int row = 0; row < n; ++row)
    for (int b = 0; b < 4; ++b)
      for (int k = 0; k < 3; ++k)
        j(row, 3 * b + k) = jb[static_cast<std::size_t>(b)][static_cast<std::size_t>(row * 3 + k)];
}

// The compact cost's 13 residuals and 13 x 12 Jacobian (its four blocks side by side).
struct compact_evaluation {
  Eigen::Matrix<double, 13, 1> r;
  Eigen::Matrix<double, 13, 12> j;
};
compact_evaluation evaluate_compact(const normal_equations_cost<scan_points_cost>& c,
                                    double const* const* x) {
  compact_evaluation out;
  Eigen::Matrix<double, 13, 3, Eigen::RowMajor> jc[4];
  double* jac[4] = {jc[0].data(), jc[1].data(), jc[2].data(), jc[3].data()};
  REQUIRE(c.Evaluate(x, out.r.data(), jac));
  for (int b = 0; b < 4; ++b) out.j.middleCols<3>(3 * b) = jc[b];
  return out;
}

}  // namespace

TEST_CASE("normal_equations_cost: the same cost, gradient and J^T J as the full scan cost") {
  const double p0[3] = {1.0, -2.0, 0.3}, v0[3] = {11.0, 0.2, 0.35};
  const double p1[3] = {3.9, -0.9, 0.41}, v1[3] = {12.5, -0.1, 0.45};
  const double* x[4] = {p0, v0, p1, v1};
  for (int per_azimuth : {1, 3})
    for (bool whitened : {false, true}) {
      CAPTURE(per_azimuth);
      CAPTURE(whitened);
      const normal_equations_cost<scan_points_cost> compact(scan_cost(per_azimuth, whitened));
      Eigen::VectorXd r;
      Eigen::MatrixXd j;
      full(compact.inner(), x, r, j);

      const auto [rcomp, jcomp] = evaluate_compact(compact, x);

      const mat12 h_ref = j.transpose() * j;
      const vec12 g_ref = j.transpose() * r;
      const double scale = h_ref.norm();
      CHECK((jcomp.transpose() * jcomp - h_ref).norm() < 1e-10 * scale);
      CHECK((jcomp.transpose() * rcomp - g_ref).norm() < 1e-9 * (1.0 + g_ref.norm()));
      CHECK(rcomp.squaredNorm() == doctest::Approx(r.squaredNorm()).epsilon(1e-12));

      // Residual-only evaluation: the same cost.
      double rv[13] = {};
      REQUIRE(compact.Evaluate(x, rv, nullptr));
      CHECK(Eigen::Map<const Eigen::Matrix<double, 13, 1>>(rv).squaredNorm() ==
            doctest::Approx(r.squaredNorm()).epsilon(1e-12));
    }
}

TEST_CASE("normal_equations_cost: a rank-deficient J keeps the gradient and the cost") {
  // One azimuth, one point: J has rank 2 of 12, so most eigenvalues are zero.
  const double p0[3] = {0.0, 0.0, 0.1}, v0[3] = {5.0, 0.0, 0.0};
  const double p1[3] = {1.2, 0.1, 0.12}, v1[3] = {5.0, 0.0, 0.1};
  const double* x[4] = {p0, v0, p1, v1};
  auto inner = std::make_unique<scan_points_cost>();
  inner->add_azimuth(window_time::at(0.1, 0.25, interpolation::gp),
                     {point_match{10.0, 2.0, 11.5, 3.1, 1.0}});
  const normal_equations_cost<scan_points_cost> compact(std::move(inner));
  Eigen::VectorXd r;
  Eigen::MatrixXd j;
  full(compact.inner(), x, r, j);
  const auto [rcomp, jcomp] = evaluate_compact(compact, x);
  CHECK((jcomp.transpose() * rcomp - j.transpose() * r).norm() < 1e-9);
  CHECK(rcomp.squaredNorm() == doctest::Approx(r.squaredNorm()).epsilon(1e-12));
  CHECK(std::isfinite(rcomp.sum()));
}

TEST_CASE("normal_equations_cost: Ceres reaches the full cost's minimum") {
  // Solve the same problem with the full and the compact cost; p0 and v0 held fixed.
  auto solve = [](bool compact) {
    double p0[3] = {1.0, -2.0, 0.3}, v0[3] = {11.0, 0.2, 0.35};
    double p1[3] = {3.9, -0.9, 0.41}, v1[3] = {12.5, -0.1, 0.45};
    ceres::Problem problem;
    if (compact)
      problem.AddResidualBlock(new normal_equations_cost<scan_points_cost>(scan_cost(3)), nullptr,
                               p0, v0, p1, v1);
    else
      problem.AddResidualBlock(scan_cost(3).release(), nullptr, p0, v0, p1, v1);
    problem.SetParameterBlockConstant(p0);
    problem.SetParameterBlockConstant(v0);
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = 50;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    REQUIRE(summary.IsSolutionUsable());
    return Eigen::Matrix<double, 6, 1>(p1[0], p1[1], p1[2], v1[0], v1[1], v1[2]);
  };
  const auto a = solve(false), b = solve(true);
  CHECK((a - b).norm() < 1e-7);
}
