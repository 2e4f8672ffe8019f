// SPDX-License-Identifier: BSD-3-Clause
#include <memory>
#include <vector>

#include <radar_extract/odometry/point_to_point_cost.hpp>
#include <radar_extract/odometry/scan_points_cost.hpp>

#include "doctest_glog.hpp"

using namespace radar_extract::odometry;

// The reference: one autodiff azimuth_points_cost per azimuth, stacked. The fast cost must give
// the same residuals and Jacobians (it shares the knot terms and chains point Jacobians by hand).
TEST_CASE("scan_points_cost: equals the stacked per-azimuth autodiff costs") {
  const double dt = 0.25;
  const double p0[3] = {1.0, -2.0, 0.3}, v0[3] = {11.0, 0.2, 0.35};
  const double p1[3] = {3.9, -0.9, 0.41}, v1[3] = {12.5, -0.1, 0.45};
  const double* params[4] = {p0, v0, p1, v1};
  for (auto mode : {interpolation::gp, interpolation::constant_velocity}) {
    scan_points_cost fast;
    std::vector<std::unique_ptr<ceres::CostFunction>> reference;
    // Times before knot k, inside the window (including small tau) and after knot k1.
    int seed = 0;
    for (double tau : {-0.01, 0.0, 1e-4, 0.05, 0.125, 0.2, 0.25, 0.27}) {
      std::vector<point_match> m;
      for (int i = 0; i < 3; ++i, ++seed)
        m.push_back({5.0 + seed, -3.0 + 0.5 * seed, 7.0 - 0.3 * seed, 2.0 + seed, 0.5 + 0.1 * i,
                     // whitened (beam model) and plain matches mixed
                     seed % 2 == 0 ? 1.0 : 1.4, seed % 2 == 0 ? 0.0 : -0.3 + 0.1 * i,
                     seed % 2 == 0 ? 1.0 : 0.6});
      const window_time when = window_time::at(tau, dt, mode);
      fast.add_azimuth(when, m);
      reference.emplace_back(azimuth_points_cost::make_cost(when, m));
    }
    fast.add_azimuth(window_time::at(0.1, dt, mode), {});  // empty azimuths add nothing
    const int n = fast.num_residuals();
    REQUIRE(n == 2 * 3 * 8);
    std::vector<double> r(static_cast<std::size_t>(n)), r_values(static_cast<std::size_t>(n));
    std::vector<std::vector<double>> j(4, std::vector<double>(static_cast<std::size_t>(3 * n)));
    double* jac[4] = {j[0].data(), j[1].data(), j[2].data(), j[3].data()};
    REQUIRE(fast.Evaluate(params, r.data(), jac));
    REQUIRE(fast.Evaluate(params, r_values.data(), nullptr));
    std::size_t row = 0;
    for (const auto& ref : reference) {
      const auto k = static_cast<std::size_t>(ref->num_residuals());
      std::vector<double> rr(k);
      std::vector<std::vector<double>> rj(4, std::vector<double>(3 * k));
      double* rjac[4] = {rj[0].data(), rj[1].data(), rj[2].data(), rj[3].data()};
      REQUIRE(ref->Evaluate(params, rr.data(), rjac));
      for (std::size_t i = 0; i < k; ++i) {
        CHECK(r[row + i] == doctest::Approx(rr[i]).epsilon(1e-12));
        CHECK(r_values[row + i] == doctest::Approx(rr[i]).epsilon(1e-12));
        for (std::size_t b = 0; b < 4; ++b)
          for (std::size_t c = 0; c < 3; ++c)
            CHECK(j[b][(row + i) * 3 + c] == doctest::Approx(rj[b][i * 3 + c]).epsilon(1e-10));
      }
      row += k;
    }
    // A constant block (nullptr) is skipped, the others stay filled.
    std::vector<double> j2(static_cast<std::size_t>(3 * n), -7.0);
    double* partial[4] = {nullptr, nullptr, j2.data(), nullptr};
    REQUIRE(fast.Evaluate(params, r.data(), partial));
    for (std::size_t i = 0; i < j2.size(); ++i) CHECK(j2[i] == doctest::Approx(j[2][i]));
  }
}
