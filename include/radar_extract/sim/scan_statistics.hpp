// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::sim {

/// Byte-value statistics of one range band [lo, hi) metres.
struct band_statistics {
  double lo_m = 0.0;
  double hi_m = 0.0;
  double median = 0.0;  ///< byte value, exact from the 256-level histogram
  double p90 = 0.0;
  double p99 = 0.0;
};

/// @brief Statistics that characterise how a scan looks, shared by the realism test, the
/// calibration and docs/simulator.md. All are computed on the raw bytes.
struct scan_statistics {
  std::vector<band_statistics> bands;
  double noise_near_byte = 0.0;     ///< median byte over 5-40 m
  double noise_far_byte = 0.0;      ///< median byte over 80-150 m (noise-dominated)
  double noise_trend_byte = 0.0;    ///< far minus near: how the floor falls with range
  double fraction_above_025 = 0.0;  ///< cells with z = b/255 > 0.25 over 2-80 m
  double fraction_above_035 = 0.0;  ///< cells with z > 0.35 over 2-80 m
  double mean_run_bins = 0.0;       ///< mean length of runs of z > 0.35 along range, 2-80 m
  double mean_run_m = 0.0;          ///< the same in metres
};

/// The default bands (metres): 2-5, 5-10, 10-20, 20-40, 40-80, 80-150.
[[nodiscard]] inline std::vector<std::array<double, 2>> default_bands() {
  return {{2, 5}, {5, 10}, {10, 20}, {20, 40}, {40, 80}, {80, 150}};
}

namespace detail {
/// The q-quantile (lower) of a 256-bin histogram.
[[nodiscard]] inline double histogram_quantile(const std::array<std::uint64_t, 256>& h, double q) {
  std::uint64_t total = 0;
  for (auto c : h) total += c;
  if (total == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::floor(q * static_cast<double>(total - 1)));
  std::uint64_t acc = 0;
  for (std::size_t v = 0; v < 256; ++v) {
    acc += h[v];
    if (acc > rank) return static_cast<double>(v);
  }
  return 255.0;
}
}  // namespace detail

/// Computes the statistics of one scan. Bands beyond the scan's last range are empty (0).
[[nodiscard]] inline scan_statistics compute_scan_statistics(
    const polar_scan_view<std::uint8_t>& scan,
    const std::vector<std::array<double, 2>>& bands = default_bands()) {
  if (scan.empty()) throw input_error("compute_scan_statistics", "empty scan");
  const auto bin_range = [&](double lo_m, double hi_m) {
    const double a = std::ceil(scan.bin_of_range(lo_m));
    const double b = std::ceil(scan.bin_of_range(hi_m));
    const double n = static_cast<double>(scan.bin_count);
    return std::array<std::size_t, 2>{static_cast<std::size_t>(std::clamp(a, 0.0, n)),
                                      static_cast<std::size_t>(std::clamp(b, 0.0, n))};
  };
  const auto histogram = [&](double lo_m, double hi_m) {
    std::array<std::uint64_t, 256> h{};
    const auto [a, b] = bin_range(lo_m, hi_m);
    for (std::size_t i = 0; i < scan.azimuth_count; ++i)
      for (std::size_t j = a; j < b; ++j) ++h[scan.at(i, j)];
    return h;
  };
  scan_statistics s;
  for (const auto& band : bands) {
    const auto h = histogram(band[0], band[1]);
    s.bands.push_back({band[0], band[1], detail::histogram_quantile(h, 0.5),
                       detail::histogram_quantile(h, 0.9), detail::histogram_quantile(h, 0.99)});
  }
  s.noise_near_byte = detail::histogram_quantile(histogram(5.0, 40.0), 0.5);
  s.noise_far_byte = detail::histogram_quantile(histogram(80.0, 150.0), 0.5);
  s.noise_trend_byte = s.noise_far_byte - s.noise_near_byte;
  const auto [a, b] = bin_range(2.0, 80.0);
  std::uint64_t above25 = 0, above35 = 0, runs = 0, run_cells = 0;
  for (std::size_t i = 0; i < scan.azimuth_count; ++i) {
    std::size_t run = 0;
    for (std::size_t j = a; j < b; ++j) {
      const double z = scan.at(i, j) / 255.0;
      above25 += z > 0.25 ? 1U : 0U;
      if (z > 0.35) {
        ++above35;
        ++run;
      } else if (run > 0) {
        ++runs;
        run_cells += run;
        run = 0;
      }
    }
    if (run > 0) {
      ++runs;
      run_cells += run;
    }
  }
  const double cells = static_cast<double>((b - a) * scan.azimuth_count);
  s.fraction_above_025 = cells > 0 ? static_cast<double>(above25) / cells : 0.0;
  s.fraction_above_035 = cells > 0 ? static_cast<double>(above35) / cells : 0.0;
  s.mean_run_bins = runs > 0 ? static_cast<double>(run_cells) / static_cast<double>(runs) : 0.0;
  s.mean_run_m = s.mean_run_bins * scan.range_resolution;
  return s;
}

}  // namespace radar_extract::sim
