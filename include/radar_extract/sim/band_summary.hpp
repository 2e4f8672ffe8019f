// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/polar_scan.hpp>
#include <radar_extract/sim/scan_statistics.hpp>

namespace radar_extract::sim {

/// The range bands of the calibration's target 2 (metres): 2-10, 10-20, 20-40, 40-80.
[[nodiscard]] inline std::vector<std::array<double, 2>> calibration_bands() {
  return {{2, 10}, {10, 20}, {20, 40}, {40, 80}};
}

/// The index of the band of `bands` that holds bin `bin` of `scan`, or nullopt outside them:
/// the band whose bins_of_band() contains it, so a bin belongs to a band exactly when
/// band_summary counts it there ([lo, hi) in range).
[[nodiscard]] inline std::optional<std::size_t> band_of_bin(
    const polar_scan_view<std::uint8_t>& scan, std::size_t bin,
    const std::vector<std::array<double, 2>>& bands) noexcept {
  for (std::size_t b = 0; b < bands.size(); ++b) {
    const auto [first, last] = bins_of_band(scan, bands[b][0], bands[b][1]);
    if (bin >= first && bin < last) return b;
  }
  return std::nullopt;
}

/// @brief Per-band byte median / p90 / p99 over several scans (each scan's quantile, averaged
/// over scans): what docs/simulator.md compares between real and simulated scans.
class band_summary {
 public:
  static constexpr std::size_t quantiles = 3;  ///< median, p90, p99

  void add(const polar_scan_view<std::uint8_t>& scan) {
    const auto bands = calibration_bands();
    for (std::size_t b = 0; b < sums_.size(); ++b) {
      const auto h = band_histogram(scan, bands[b][0], bands[b][1]);
      sums_[b][0] += detail::histogram_quantile(h, 0.5);
      sums_[b][1] += detail::histogram_quantile(h, 0.9);
      sums_[b][2] += detail::histogram_quantile(h, 0.99);
    }
    ++scans_;
  }
  [[nodiscard]] std::size_t scans() const noexcept { return scans_; }
  [[nodiscard]] std::size_t band_count() const noexcept { return sums_.size(); }
  /// Mean over scans of quantile `q` (0 median, 1 p90, 2 p99) of band `band`.
  [[nodiscard]] double at(std::size_t band, std::size_t q) const {
    if (scans_ == 0) throw input_error("band_summary", "no scans added");
    return sums_.at(band).at(q) / static_cast<double>(scans_);
  }
  /// at() relative to `reference` minus 1 (0.1 = 10 % above).
  [[nodiscard]] double relative_error(const band_summary& reference, std::size_t band,
                                      std::size_t q) const {
    return at(band, q) / reference.at(band, q) - 1.0;
  }
  /// How many of the band x quantile cells are within `tolerance` of `reference`.
  [[nodiscard]] std::size_t within(const band_summary& reference, double tolerance) const {
    std::size_t n = 0;
    for (std::size_t b = 0; b < sums_.size(); ++b)
      for (std::size_t q = 0; q < quantiles; ++q)
        n += std::abs(relative_error(reference, b, q)) <= tolerance ? 1U : 0U;
    return n;
  }

 private:
  std::vector<std::array<double, quantiles>> sums_ =
      std::vector<std::array<double, quantiles>>(calibration_bands().size());
  std::size_t scans_ = 0;
};

}  // namespace radar_extract::sim
