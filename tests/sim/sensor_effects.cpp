// SPDX-License-Identifier: BSD-3-Clause
// The sensor effects calibrated against real scans: world-fixed clutter field, per-azimuth
// receiver gain, sensor-fixed vehicle returns, receiver compression and the range correlation
// of the noise speckle.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/sim/detail/correlated_speckle.hpp>
#include <radar_extract/sim/radar_simulator.hpp>

using namespace radar_extract;

namespace {

sim::sensor_profile quiet_profile() {
  auto p = sim::profile_oxford();
  p.bin_count = 1200;
  p.range_resolution_m = 0.05;
  p.interference_probability = 0.0;
  p.azimuth_smear_db = -200.0;
  p.range_tail_db = -200.0;
  p.ghost_threshold_byte = 255.0;
  p.noise_floor = {{0.0, 6.0}};
  p.vehicle_returns.clear();
  return p;
}

sim::trajectory straight(double speed_mps) {
  return sim::trajectory({0, 0, 0}, 0, 0.01, std::vector<sim::body_velocity>(400, {speed_mps, 0}));
}

// Mean byte over the cells of one scan whose world position falls in a disc.
double mean_byte_in_disc(const polar_scan<std::uint8_t>& s, const sim::trajectory& path,
                         Eigen::Vector2d centre, double radius) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t a = 0; a < s.azimuth_count(); ++a) {
    const auto pose = path.pose_at_us(s.timestamps_us()[a]);
    const double ang = pose.theta + s.azimuths_rad()[a];
    for (std::size_t j = 0; j < s.bin_count(); ++j) {
      const double r = s.view().range_of_bin(static_cast<double>(j));
      const Eigen::Vector2d w(pose.x + r * std::cos(ang), pose.y + r * std::sin(ang));
      if ((w - centre).norm() > radius) continue;
      sum += s.at(a, j);
      ++n;
    }
  }
  REQUIRE(n > 50);
  return sum / static_cast<double>(n);
}

// Sample autocorrelation at `lag` of the bytes of bins [from, to) of every row, rows pooled.
double byte_autocorrelation(const polar_scan<std::uint8_t>& s, std::size_t from, std::size_t to,
                            std::size_t lag) {
  double sum = 0.0, sq = 0.0, cross = 0.0;
  std::size_t n = 0, pairs = 0;
  for (std::size_t a = 0; a < s.azimuth_count(); ++a)
    for (std::size_t j = from; j < to; ++j) {
      sum += s.at(a, j);
      sq += s.at(a, j) * s.at(a, j);
      ++n;
    }
  const double mean = sum / static_cast<double>(n);
  const double var = sq / static_cast<double>(n) - mean * mean;
  for (std::size_t a = 0; a < s.azimuth_count(); ++a)
    for (std::size_t j = from; j + lag < to; ++j) {
      cross += (s.at(a, j) - mean) * (s.at(a, j + lag) - mean);
      ++pairs;
    }
  return cross / static_cast<double>(pairs) / var;
}

}  // namespace

TEST_CASE("sim sensor effects: correlated speckle is unit exponential, correlated as its window") {
  // Complex Gaussian noise through a Gaussian amplitude window exp(-i^2 / (2 s^2)): the power
  // is exponential (P(e > x) = exp(-x)) and its autocorrelation at lag l is the squared
  // window autocorrelation, exp(-l^2 / (2 s^2)) (continuous closed form; s = 4.2 bins here).
  const double width = 7.0;
  const double s = width / (2.0 * std::sqrt(std::log(2.0)));
  const std::size_t n = std::size_t{1} << 16;
  const sim::detail::correlated_speckle speckle(width, 100, 11, 16);
  const float* row = speckle.row(0);
  std::vector<double> e(row, row + n);
  double mean = 0.0, above1 = 0.0, above3 = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    mean += e[j] / static_cast<double>(n);
    above1 += e[j] > 1.0 ? 1.0 / static_cast<double>(n) : 0.0;
    above3 += e[j] > 3.0 ? 1.0 / static_cast<double>(n) : 0.0;
  }
  CHECK(mean == doctest::Approx(1.0).epsilon(1e-4));
  CHECK(above1 == doctest::Approx(std::exp(-1.0)).epsilon(0.04));
  CHECK(above3 == doctest::Approx(std::exp(-3.0)).epsilon(0.15));
  for (const std::size_t lag : {1U, 4U, 8U, 16U}) {
    double c = 0.0, v = 0.0;
    for (std::size_t j = 0; j + lag < n; ++j) {
      c += (e[j] - 1.0) * (e[j + lag] - 1.0);
      v += (e[j] - 1.0) * (e[j] - 1.0);
    }
    const auto l = static_cast<double>(lag);
    INFO("lag " << lag);
    CHECK(c / v == doctest::Approx(std::exp(-l * l / (2.0 * s * s))).epsilon(0.03).scale(1.0));
  }
  // A row starting near the end reads on into the repeated start (no wrap inside a row).
  CHECK(speckle.row(n - 1)[1] == row[0]);
  CHECK_THROWS_AS(sim::detail::correlated_speckle(0.0, 10, 1), input_error);
}

TEST_CASE("sim sensor effects: noise_correlation_m correlates the noise floor along range") {
  auto p = quiet_profile();
  p.noise_floor = {{0.0, 40.0}};  // 100 counts: quantisation keeps the speckle's shape
  const sim::scene empty;
  const auto path = straight(0.0);
  polar_scan<std::uint8_t> white, correlated;
  p.noise_correlation_m = 0.0;
  sim::radar_simulator(empty, p, 5).simulate(path, 0, 0, white);
  p.noise_correlation_m = 0.35;  // 7 bins of 0.05 m
  sim::radar_simulator(empty, p, 5).simulate(path, 0, 0, correlated);
  // Independent speckle: neighbours uncorrelated (the per-azimuth gain adds nothing here);
  // correlated: close to the window's lag-1 value (the byte scale lowers it a little).
  CHECK(std::abs(byte_autocorrelation(white, 100, 1100, 1)) < 0.05);
  CHECK(byte_autocorrelation(correlated, 100, 1100, 1) > 0.9);
  CHECK(byte_autocorrelation(correlated, 100, 1100, 20) < 0.1);
  // The level is the same: the speckle's marginal is unchanged.
  double mw = 0.0, mc = 0.0;
  for (std::size_t k = 0; k < white.samples().size(); ++k) {
    mw += white.samples()[k];
    mc += correlated.samples()[k];
  }
  CHECK(mc / mw == doctest::Approx(1.0).epsilon(0.02));
}

TEST_CASE("sim sensor effects: the clutter field is fixed in the world, not to the sensor") {
  auto p = quiet_profile();
  p.clutter_floor = {{0.0, 40.0}};
  p.clutter_spread_db = 15.0;
  p.clutter_cell_m = 6.0;
  const sim::scene empty;
  sim::radar_simulator radar(empty, p, 7);
  const auto path = straight(8.0);
  polar_scan<std::uint8_t> first, second;
  radar.simulate(path, 0, 0, first);
  radar.simulate(path, 2000000, 1, second);  // 16 m further on
  // The same world patches look alike in both scans (speckle aside) ...
  std::vector<double> a, b;
  for (double x = 20.0; x <= 40.0; x += 6.0)
    for (double y = -20.0; y <= 20.0; y += 6.0) {
      a.push_back(mean_byte_in_disc(first, path, {x, y}, 1.0));
      b.push_back(mean_byte_in_disc(second, path, {x, y}, 1.0));
    }
  double ma = 0, mb = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ma += a[k] / static_cast<double>(a.size());
    mb += b[k] / static_cast<double>(b.size());
  }
  double cov = 0, va = 0, vb = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    cov += (a[k] - ma) * (b[k] - mb);
    va += (a[k] - ma) * (a[k] - ma);
    vb += (b[k] - mb) * (b[k] - mb);
  }
  const double correlation = cov / std::sqrt(va * vb);
  CHECK(correlation > 0.8);
  // ... and the patches differ from each other by several bytes (the field's spread).
  CHECK(std::sqrt(va / static_cast<double>(a.size())) > 3.0);
}

TEST_CASE("sim sensor effects: vehicle returns sit at their range inside their sector only") {
  auto p = quiet_profile();
  p.vehicle_returns = {{150.0, 210.0, 2.5, 120.0}};
  p.speckle = false;
  p.scatterer_spread_db = 0.0;
  const sim::scene empty;
  sim::radar_simulator radar(empty, p, 3);
  polar_scan<std::uint8_t> s;
  const auto path = straight(0.0);
  radar.simulate(path, 0, 0, s);
  const std::size_t bin = static_cast<std::size_t>(std::lround(2.5 / 0.05));
  std::size_t inside = 0, outside_bright = 0;
  for (std::size_t a = 0; a < s.azimuth_count(); ++a) {
    const double deg = s.azimuths_rad()[a] * 180.0 / std::numbers::pi;
    const bool in_sector = deg >= 150.0 && deg < 210.0;
    const auto* row = &s.at(a, 0);
    const auto peak = std::max_element(row, row + 200) - row;
    if (in_sector) {
      inside += 1;
      CHECK(static_cast<std::size_t>(peak) == bin);
      CHECK(row[bin] == doctest::Approx(120.0).epsilon(0.02));
    } else {
      outside_bright += row[bin] > 40 ? 1U : 0U;
    }
  }
  CHECK(inside == 67);  // azimuths 167..233 of 400 (0.9 deg apart) lie in [150, 210) deg
  CHECK(outside_bright == 0);
}

TEST_CASE("sim sensor effects: receiver compression keeps bytes below the saturation level") {
  auto p = quiet_profile();
  p.speckle = false;
  p.saturation_byte = 150.0;
  sim::scene world;
  world.poles.push_back({{10.0, 0.0}, 0.1, 40.0});  // far stronger than full scale
  sim::radar_simulator radar(world, p, 1);
  polar_scan<std::uint8_t> s;
  radar.simulate(straight(0.0), 0, 0, s);
  const auto peak = *std::max_element(s.samples().begin(), s.samples().end());
  CHECK(peak <= 150);
  CHECK(peak >= 140);  // compressed, not lost
}
