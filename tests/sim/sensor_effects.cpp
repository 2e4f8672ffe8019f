// SPDX-License-Identifier: BSD-3-Clause
// The sensor effects calibrated against real scans: world-fixed clutter field, per-azimuth
// receiver gain, sensor-fixed vehicle returns and receiver compression.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <doctest/doctest.h>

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

}  // namespace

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
