// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Seeded random scans for the CFAR tests.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include <radar_extract/polar_scan.hpp>

namespace radar_extract::test {

/// Radar-like bytes: a per-row noise floor with Gaussian spread, sparse targets and plateaus.
inline polar_scan<std::uint8_t> radar_like_scan(std::size_t rows, std::size_t bins, double res,
                                                double offset, std::uint32_t seed) {
  polar_scan<std::uint8_t> scan(rows, bins, res, offset);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 6.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t a = 0; a < rows; ++a) {
    scan.timestamps_us()[a] = 1'000'000 + static_cast<std::int64_t>(a) * 625;
    const double floor = 50.0 + 30.0 * u(rng);
    double target = 0.0;
    std::size_t target_left = 0;
    for (std::size_t j = 0; j < bins; ++j) {
      if (target_left == 0 && u(rng) < 0.01) {
        target = 10.0 + 60.0 * u(rng);
        target_left = 1 + static_cast<std::size_t>(8.0 * u(rng));
      }
      double v = floor + noise(rng);
      if (target_left > 0) {
        v += target;
        --target_left;
      }
      scan.at(a, j) = static_cast<std::uint8_t>(std::clamp(std::round(v), 0.0, 255.0));
    }
  }
  return scan;
}

/// Uniform random bytes over the whole 0..255 range.
inline polar_scan<std::uint8_t> uniform_scan(std::size_t rows, std::size_t bins, double res,
                                             std::uint32_t seed) {
  polar_scan<std::uint8_t> scan(rows, bins, res, 0.0);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t a = 0; a < rows; ++a) {
    scan.timestamps_us()[a] = static_cast<std::int64_t>(a);
    for (std::size_t j = 0; j < bins; ++j) scan.at(a, j) = static_cast<std::uint8_t>(byte(rng));
  }
  return scan;
}

/// The first `rows` azimuths of a scan (keeps sanitizer runs short).
inline polar_scan<std::uint8_t> first_rows(const polar_scan<std::uint8_t>& s, std::size_t rows) {
  rows = std::min(rows, s.azimuth_count());
  polar_scan<std::uint8_t> c(rows, s.bin_count(), s.range_resolution(), s.range_offset());
  for (std::size_t a = 0; a < rows; ++a) {
    c.timestamps_us()[a] = s.timestamps_us()[a];
    c.set_encoder(a, s.encoders()[a]);
    for (std::size_t j = 0; j < s.bin_count(); ++j) c.at(a, j) = s.at(a, j);
  }
  return c;
}

/// The same scan with float samples.
inline polar_scan<float> to_float(const polar_scan<std::uint8_t>& s) {
  polar_scan<float> f(s.azimuth_count(), s.bin_count(), s.range_resolution(), s.range_offset());
  for (std::size_t a = 0; a < s.azimuth_count(); ++a) {
    f.timestamps_us()[a] = s.timestamps_us()[a];
    f.set_encoder(a, s.encoders()[a]);
    for (std::size_t j = 0; j < s.bin_count(); ++j) f.at(a, j) = static_cast<float>(s.at(a, j));
  }
  return f;
}

}  // namespace radar_extract::test
