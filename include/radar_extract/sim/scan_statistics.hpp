// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <radar_extract/cfar/presets.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/extractors/presets.hpp>
#include <radar_extract/point_cloud.hpp>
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
  double k_strongest_points = 0.0;  ///< points from K-strongest with the paper preset
  double ca_cfar_points = 0.0;      ///< points from CA-CFAR with the paper preset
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

/// The bins [first, last) of `scan` that a range band [lo_m, hi_m) holds: bin j is in when
/// lo <= range_of_bin(j) < hi, taken on the bin edges ceil(bin_of_range(lo)) and
/// ceil(bin_of_range(hi)), clamped to the scan. The one band-membership rule of the simulator's
/// statistics (compute_scan_statistics, band_summary, band_of_bin).
[[nodiscard]] inline std::array<std::size_t, 2> bins_of_band(
    const polar_scan_view<std::uint8_t>& scan, double lo_m, double hi_m) noexcept {
  const double n = static_cast<double>(scan.bin_count);
  const auto edge = [&](double r_m) {
    return static_cast<std::size_t>(std::clamp(std::ceil(scan.bin_of_range(r_m)), 0.0, n));
  };
  return {edge(lo_m), edge(hi_m)};
}

/// The 256-level histogram of the bytes of every azimuth in range band [lo_m, hi_m)
/// (bins_of_band).
[[nodiscard]] inline std::array<std::uint64_t, 256> band_histogram(
    const polar_scan_view<std::uint8_t>& scan, double lo_m, double hi_m) {
  std::array<std::uint64_t, 256> h{};
  const auto [a, b] = bins_of_band(scan, lo_m, hi_m);
  for (std::size_t i = 0; i < scan.azimuth_count; ++i)
    for (std::size_t j = a; j < b; ++j) ++h[scan.at(i, j)];
  return h;
}

/// Computes the statistics of one scan. Bands beyond the scan's last range are empty (0).
/// Point counts use the paper presets of `preset` (F2 suits Oxford's 0.0432 m too).
[[nodiscard]] inline scan_statistics compute_scan_statistics(
    const polar_scan_view<std::uint8_t>& scan, cfar::dataset preset = cfar::dataset::f2,
    const std::vector<std::array<double, 2>>& bands = default_bands()) {
  if (scan.empty()) throw input_error("compute_scan_statistics", "empty scan");
  scan_statistics s;
  for (const auto& band : bands) {
    const auto h = band_histogram(scan, band[0], band[1]);
    s.bands.push_back({band[0], band[1], detail::histogram_quantile(h, 0.5),
                       detail::histogram_quantile(h, 0.9), detail::histogram_quantile(h, 0.99)});
  }
  s.noise_near_byte = detail::histogram_quantile(band_histogram(scan, 5.0, 40.0), 0.5);
  s.noise_far_byte = detail::histogram_quantile(band_histogram(scan, 80.0, 150.0), 0.5);
  s.noise_trend_byte = s.noise_far_byte - s.noise_near_byte;
  const auto [a, b] = bins_of_band(scan, 2.0, 80.0);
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
  point_cloud cloud;
  extractors::presets::kstrong(preset).extract(scan, cloud);
  s.k_strongest_points = static_cast<double>(cloud.size());
  cloud.clear();
  cfar::presets::ca(preset).extract(scan, cloud);
  s.ca_cfar_points = static_cast<double>(cloud.size());
  return s;
}

/// @brief One statistic compared between real and simulated scans.
struct statistic_band {
  std::string name;
  double real_mean = 0.0;
  double real_min = 0.0;
  double real_max = 0.0;
  double lo = 0.0;  ///< accepted band for the simulated mean
  double hi = 0.0;
  double sim_mean = 0.0;
  [[nodiscard]] bool inside() const noexcept { return sim_mean >= lo && sim_mean <= hi; }
};

/// The statistics as (name, value, is_byte_valued) in a fixed order.
[[nodiscard]] inline std::vector<std::pair<std::string, std::pair<double, bool>>> named_values(
    const scan_statistics& s) {
  std::vector<std::pair<std::string, std::pair<double, bool>>> v;
  const auto fmt = [](double x) {
    auto t = std::to_string(x);
    t.erase(t.find_last_not_of('0') + 1);
    if (!t.empty() && t.back() == '.') t.pop_back();
    return t;
  };
  for (const auto& b : s.bands) {
    const std::string band = fmt(b.lo_m) + "-" + fmt(b.hi_m) + " m";
    v.push_back({"median " + band, {b.median, true}});
    v.push_back({"p90 " + band, {b.p90, true}});
    v.push_back({"p99 " + band, {b.p99, true}});
  }
  v.push_back({"noise floor 5-40 m", {s.noise_near_byte, true}});
  v.push_back({"noise floor 80-150 m", {s.noise_far_byte, true}});
  v.push_back({"noise trend (far - near)", {s.noise_trend_byte, true}});
  v.push_back({"% cells z > 0.25", {100.0 * s.fraction_above_025, false}});
  v.push_back({"% cells z > 0.35", {100.0 * s.fraction_above_035, false}});
  v.push_back({"run length z > 0.35 (bins)", {s.mean_run_bins, false}});
  v.push_back({"K-strongest points", {s.k_strongest_points, false}});
  v.push_back({"CA-CFAR points", {s.ca_cfar_points, false}});
  return v;
}

/// @brief Compares simulated against real scans statistic by statistic. The band for the
/// simulated mean is the real [min, max] widened by a tolerance: for byte-valued statistics
/// max(3 sigma, 15 % of the real mean, 6 bytes); for fractions, run lengths and point counts
/// max(3 sigma, 25 % of the real mean). Sigma is the spread among the real scans; the floors
/// exist because consecutive real scans of one street vary far less than scenes do.
[[nodiscard]] inline std::vector<statistic_band> compare_statistics(
    const std::vector<scan_statistics>& real, const std::vector<scan_statistics>& simulated) {
  if (real.empty() || simulated.empty())
    throw input_error("compare_statistics", "needs real and simulated statistics");
  std::vector<statistic_band> out;
  const auto first = named_values(real.front());
  for (std::size_t i = 0; i < first.size(); ++i) {
    statistic_band b;
    b.name = first[i].first;
    const bool bytes = first[i].second.second;
    double sum = 0.0, sum2 = 0.0;
    b.real_min = b.real_max = first[i].second.first;
    for (const auto& r : real) {
      const double x = named_values(r)[i].second.first;
      sum += x;
      sum2 += x * x;
      b.real_min = std::min(b.real_min, x);
      b.real_max = std::max(b.real_max, x);
    }
    const double n = static_cast<double>(real.size());
    b.real_mean = sum / n;
    const double sigma = std::sqrt(std::max(0.0, sum2 / n - b.real_mean * b.real_mean));
    const double tol = bytes ? std::max({3.0 * sigma, 0.15 * std::abs(b.real_mean), 6.0})
                             : std::max(3.0 * sigma, 0.25 * std::abs(b.real_mean));
    b.lo = b.real_min - tol;
    b.hi = b.real_max + tol;
    for (const auto& s : simulated) b.sim_mean += named_values(s)[i].second.first;
    b.sim_mean /= static_cast<double>(simulated.size());
    out.push_back(b);
  }
  return out;
}

}  // namespace radar_extract::sim
