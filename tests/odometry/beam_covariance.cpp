// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <radar_extract/error.hpp>
#include <radar_extract/odometry/beam_covariance.hpp>
#include <radar_extract/odometry/ct_icp/settings.hpp>
#include <radar_extract/odometry/scan_points_cost.hpp>

#include "doctest_glog.hpp"

using namespace radar_extract::odometry;

namespace {

// |L e|^2 of a match whitened by `beam_whitening`.
double whitened_sq(const point_match& m, const Eigen::Vector2d& e) {
  const auto [rx, ry] = m.whiten(e.x(), e.y());
  return rx * rx + ry * ry;
}

}  // namespace

TEST_CASE("beam_whitening: the residual against the closed form of the beam's covariance") {
  // A 1.8 deg two-way -3 dB beam is a Gaussian lobe of sigma 1.8 / (2 sqrt(2 ln 2)) deg.
  const beam_model beam = beam_model::of(1.8, 0.0438, 0.1);
  CHECK(beam.beam_sigma_rad ==
        doctest::Approx(1.8 / 2.3548200450309493 * std::numbers::pi / 180.0).epsilon(1e-12));
  CHECK(beam.range_sigma_m == 0.0438);
  const Eigen::Vector2d sensor(3.0, -1.0);
  for (double range : {2.0, 20.0, 120.0})
    for (double bearing : {0.0, 0.7, 2.5, -1.9}) {
      CAPTURE(range);
      CAPTURE(bearing);
      const Eigen::Vector2d u(std::cos(bearing), std::sin(bearing)), v(-u.y(), u.x());
      const Eigen::Vector2d p = sensor + range * u;
      // Scan and map point at one place: both contribute, along u the range sigma, along v
      // range x beam sigma; the floor adds to both directions once.
      const double f2 = beam.floor_m * beam.floor_m;
      const double along = 2.0 * beam.range_sigma_m * beam.range_sigma_m + f2;
      const double across = 2.0 * std::pow(range * beam.beam_sigma_rad, 2) + f2;
      point_match shape;
      beam_whitening(beam, sensor, p, p, shape);
      CHECK(shape.lxx > 0.0);
      CHECK(shape.lyy >= 0.0);
      beam_model abs_beam = beam;
      abs_beam.absolute = true;
      point_match absolute;
      beam_whitening(abs_beam, sensor, p, p, absolute);
      for (double a : {1.0, 0.0, -0.4})
        for (double b : {0.0, 1.0, 0.3}) {
          const Eigen::Vector2d e = a * u + b * v;
          const double mahalanobis = a * a / along + b * b / across;
          CHECK(whitened_sq(shape, e) ==
                doctest::Approx(2.0 * mahalanobis / (1.0 / along + 1.0 / across)).epsilon(1e-9));
          CHECK(whitened_sq(absolute, e) == doctest::Approx(f2 * mahalanobis).epsilon(1e-9));
        }
    }
  // The map point seen along another ray adds its own covariance (its range along its ray).
  const Eigen::Vector2d q(sensor + Eigen::Vector2d(50.0, 0.0)), m(sensor + Eigen::Vector2d(0, 40));
  point_match two;
  beam_whitening(beam, sensor, q, m, two);
  const double s2 = beam.range_sigma_m * beam.range_sigma_m, f2 = beam.floor_m * beam.floor_m;
  const double xx = s2 + std::pow(40.0 * beam.beam_sigma_rad, 2) + f2;
  const double yy = std::pow(50.0 * beam.beam_sigma_rad, 2) + s2 + f2;
  const double trace_info = 1.0 / xx + 1.0 / yy;
  CHECK(whitened_sq(two, {1.0, 0.0}) == doctest::Approx(2.0 / xx / trace_info).epsilon(1e-9));
  CHECK(whitened_sq(two, {0.0, 1.0}) == doctest::Approx(2.0 / yy / trace_info).epsilon(1e-9));
}

// Returns blurred across their beam (their bearing off by range x sigma x noise) and near the
// sensor as well as far: plain point-to-point weighs a far return's lateral error as much as a
// near one's, so its heading scatters more than the beam-aware cost's, which weighs each
// direction of each pair by its covariance (weighted least squares: never worse on average).
TEST_CASE("beam_whitening: lateral blur scatters the plain cost's heading, not the beam-aware") {
  const beam_model beam = beam_model::of(1.8, 0.0438, 0.01);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const vec3<double> truth(1.5, -0.4, 0.02);
  const double c = std::cos(truth[2]), s = std::sin(truth[2]);
  double plain_sq = 0.0, beam_sq = 0.0;
  const int trials = 60;
  for (int t = 0; t < trials; ++t) {
    std::vector<point_match> plain, aware;
    for (int i = 0; i < 150; ++i) {
      // Map points (world) with ranges from 2 to 200 m, log-uniform as a street's returns.
      const double range = 2.0 * std::pow(100.0, unit(rng));
      const double bearing = 2.0 * std::numbers::pi * unit(rng);
      const Eigen::Vector2d ray(range * std::cos(bearing), range * std::sin(bearing));
      const Eigen::Vector2d world = truth.head<2>() + ray;
      // The return in the sensor frame, off along the ray by the range sigma and across it by
      // range x the beam's sigma.
      const double r_seen = range + beam.range_sigma_m * noise(rng);
      const double b_seen = bearing - truth[2] + beam.beam_sigma_rad * noise(rng);
      point_match m{r_seen * std::cos(b_seen), r_seen * std::sin(b_seen), world.x(), world.y(),
                    1.0};
      plain.push_back(m);
      const Eigen::Vector2d placed(truth[0] + c * m.qx - s * m.qy, truth[1] + s * m.qx + c * m.qy);
      beam_whitening(beam, truth.head<2>(), placed, world, m);
      aware.push_back(m);
    }
    // A rigid solve: one time (the pose of knot k1), Gauss-Newton on the cost's own normal
    // equations over that pose's three parameters, the other knots fixed.
    auto heading_error = [&](const std::vector<point_match>& matches) {
      scan_points_cost cost;
      cost.add_azimuth(window_time::at(0.25, 0.25, interpolation::constant_velocity), matches);
      double p0[3] = {0.0, 0.0, 0.0}, v0[3] = {0.0, 0.0, 0.0}, v1[3] = {0.0, 0.0, 0.0};
      double p1[3] = {truth[0] + 0.3, truth[1] - 0.2, truth[2] + 0.01};
      const double* x[4] = {p0, v0, p1, v1};
      for (int step = 0; step < 10; ++step) {
        Eigen::Matrix<double, 12, 12> h;
        Eigen::Matrix<double, 12, 1> g;
        double rr = 0.0;
        cost.normal_equations(x, h, g, rr);
        const Eigen::Vector3d dx = h.block<3, 3>(6, 6).ldlt().solve(-g.segment<3>(6));
        for (int k = 0; k < 3; ++k) p1[k] += dx[k];
      }
      return p1[2] - truth[2];
    };
    plain_sq += std::pow(heading_error(plain), 2);
    beam_sq += std::pow(heading_error(aware), 2);
  }
  const double plain_rms = std::sqrt(plain_sq / trials), beam_rms = std::sqrt(beam_sq / trials);
  CAPTURE(plain_rms);
  CAPTURE(beam_rms);
  // Weighted least squares over these ranges: about half the plain cost's scatter.
  CHECK(beam_rms < 0.7 * plain_rms);
}

TEST_CASE("beam_covariance: the settings need the sensor's beam") {
  ct_icp_settings s;
  s.association.beam_covariance = true;
  CHECK_THROWS_AS(s.validate(), radar_extract::input_error);
  s.association.beam_width_deg = 1.8;
  CHECK_NOTHROW(s.validate());
  s.association.beam_absolute = true;
  s.association.beam_floor_m = 0.0;
  s.association.beam_range_sigma_m = 0.04;
  CHECK_THROWS_AS(s.validate(), radar_extract::input_error);
}
