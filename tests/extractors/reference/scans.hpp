// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Test scans (seeded synthetic and the real Oxford frames) and cloud comparison helpers.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>

#include "support/data.hpp"

namespace radar_extract::test {

/// A seeded radar-like 8-bit scan: noise around `floor`, flat runs (ties), strong blobs.
inline polar_scan<std::uint8_t> random_scan(std::size_t rows, std::size_t bins, unsigned seed,
                                            double res = 0.0432, double off = 0.0,
                                            double floor = 60.0) {
  polar_scan<std::uint8_t> scan(rows, bins, res, off);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(floor, 9.0);
  std::uniform_int_distribution<std::size_t> pos(0, bins - 1);
  std::uniform_int_distribution<int> width(1, 25);
  std::uniform_int_distribution<int> level(70, 255);
  std::uniform_int_distribution<int> coin(0, 9);
  for (std::size_t a = 0; a < rows; ++a) {
    auto row = scan.row(a);
    for (auto& v : row)
      v = static_cast<std::uint8_t>(std::clamp(std::lround(noise(rng)), 0L, 255L));
    if (coin(rng) == 0) {  // a flat stretch: many exact ties
      const std::size_t s = pos(rng);
      const auto lvl = static_cast<std::uint8_t>(level(rng));
      for (std::size_t j = s; j < std::min(bins, s + 60); ++j) row[j] = lvl;
    }
    for (int t = 0; t < 6; ++t) {
      const std::size_t c = pos(rng);
      const int w = width(rng);
      const int peak = level(rng);
      for (int d = -w; d <= w; ++d) {
        const auto j = static_cast<long>(c) + d;
        if (j < 0 || j >= static_cast<long>(bins)) continue;
        const double v = peak * std::exp(-0.5 * d * d / (0.2 * w * w + 1.0));
        auto& cell = row[static_cast<std::size_t>(j)];
        cell = static_cast<std::uint8_t>(std::max<double>(cell, std::min(255.0, v)));
      }
    }
    scan.timestamps_us()[a] = 1000000 + static_cast<std::int64_t>(a) * 625;
  }
  return scan;
}

/// The same scan on the float byte scale, with sub-byte noise (no exact ties).
inline polar_scan<float> to_float(const polar_scan<std::uint8_t>& in, unsigned seed) {
  polar_scan<float> out(in.azimuth_count(), in.bin_count(), in.range_resolution(),
                        in.range_offset());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> jitter(-0.45F, 0.45F);
  for (std::size_t a = 0; a < in.azimuth_count(); ++a) {
    out.set_encoder(a, in.encoders()[a]);
    out.timestamps_us()[a] = in.timestamps_us()[a];
    for (std::size_t j = 0; j < in.bin_count(); ++j)
      out.at(a, j) = std::clamp(static_cast<float>(in.at(a, j)) + jitter(rng), 0.0F, 255.0F);
  }
  return out;
}

/// Up to `max_count` real Oxford scans, or none (with a SKIPPED message) without the data.
inline std::vector<polar_scan<std::uint8_t>> oxford_scans(std::size_t max_count) {
  std::vector<polar_scan<std::uint8_t>> scans;
  const auto files = oxford_scan_files();
  for (const auto& f : files) {
    if (scans.size() >= max_count) break;
    scans.push_back(io::read_navtech_png(f));
  }
  return scans;
}

/// Number of scans the heavy real-data checks use: all in optimised builds, fewer in Debug.
inline std::size_t heavy_count() {
#ifdef NDEBUG
  return 3;
#else
  return 1;
#endif
}

/// Points in a canonical order (azimuth, range, angle, intensity).
inline std::vector<radar_point> sorted_points(const point_cloud& c) {
  std::vector<radar_point> p = c.points;
  std::sort(p.begin(), p.end(), [](const radar_point& x, const radar_point& y) {
    if (x.azimuth_index != y.azimuth_index) return x.azimuth_index < y.azimuth_index;
    if (x.range_m != y.range_m) return x.range_m < y.range_m;
    if (x.azimuth_rad != y.azimuth_rad) return x.azimuth_rad < y.azimuth_rad;
    return x.intensity < y.intensity;
  });
  return p;
}

/// Same count, and point for point the same azimuth index, timestamp and intensity, with range
/// and angle within `tol`.
inline void check_same_points(const point_cloud& fast, const point_cloud& ref, double tol = 1e-9) {
  const auto a = sorted_points(fast);
  const auto b = sorted_points(ref);
  REQUIRE(a.size() == b.size());
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool same = a[i].azimuth_index == b[i].azimuth_index &&
                      a[i].timestamp_us == b[i].timestamp_us &&
                      std::abs(a[i].range_m - b[i].range_m) <= tol &&
                      std::abs(a[i].azimuth_rad - b[i].azimuth_rad) <= tol &&
                      std::abs(a[i].x_m - b[i].x_m) <= 10 * tol &&
                      std::abs(a[i].intensity - b[i].intensity) <= 1e-3F;
    if (!same && mismatches++ < 5) {
      MESSAGE("point " << i << ": fast (az " << a[i].azimuth_index << ", r " << a[i].range_m
                       << ", t " << a[i].timestamp_us << ", I " << a[i].intensity << ") ref (az "
                       << b[i].azimuth_index << ", r " << b[i].range_m << ", t "
                       << b[i].timestamp_us << ", I " << b[i].intensity << ")");
    }
  }
  CHECK(mismatches == 0);
}

}  // namespace radar_extract::test
