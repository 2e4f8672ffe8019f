// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/sim/random.hpp>

namespace radar_extract::sim::detail {

/// @brief Unit-mean speckle of noise and clutter that is correlated along range, as on a real
/// sensor: thermal noise passes through the same range window (FFT) as a target's return, so
/// neighbouring bins share it. Built once: white complex Gaussian noise, filtered with a
/// Gaussian amplitude response whose power is `width_bins` wide at -3 dB, then |.|^2 normalised
/// to mean 1 (so each value is still a unit exponential, neighbours are correlated). Rows read
/// it from a random offset; the table is `2^length_log2` values long and repeated once past
/// its end by `row_bins`, so a row never wraps.
class correlated_speckle {
 public:
  correlated_speckle() = default;

  correlated_speckle(double width_bins, std::size_t row_bins, std::uint64_t seed,
                     unsigned length_log2 = 19) {
    if (!(width_bins > 0.0) || !(width_bins < 64.0))
      throw input_error("correlated_speckle.width_bins", "must be in (0, 64)");
    const std::size_t n = std::size_t{1} << length_log2;
    mask_ = n - 1;
    // Amplitude response h(i) = exp(-i^2 / (2 s^2)); its power exp(-i^2 / s^2) has -3 dB
    // full width 2 s sqrt(ln 2).
    const double s = width_bins / (2.0 * std::sqrt(std::log(2.0)));
    const auto half = static_cast<long>(std::ceil(3.5 * s));
    std::vector<double> h(static_cast<std::size_t>(2 * half + 1));
    for (long i = -half; i <= half; ++i) {
      const double x = static_cast<double>(i) / s;
      h[static_cast<std::size_t>(i + half)] = std::exp(-0.5 * x * x);
    }
    random_stream rng(hash_counters(seed, 0x5BEC1E5ULL));
    std::vector<std::complex<double>> white(n);
    for (auto& w : white) w = {rng.normal(), rng.normal()};
    values_.resize(n + row_bins);
    double sum = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      std::complex<double> z = 0.0;
      for (long i = -half; i <= half; ++i)
        z += h[static_cast<std::size_t>(i + half)] *
             white[(j + n + static_cast<std::size_t>(i + static_cast<long>(n))) & mask_];
      const double p = std::norm(z);
      values_[j] = static_cast<float>(p);
      sum += p;
    }
    const auto norm = static_cast<float>(static_cast<double>(n) / sum);
    for (std::size_t j = 0; j < n; ++j) values_[j] *= norm;
    for (std::size_t j = 0; j < row_bins; ++j) values_[n + j] = values_[j & mask_];
  }

  [[nodiscard]] bool empty() const noexcept { return values_.empty(); }
  /// `row_bins` consecutive values starting at a position drawn from `bits`.
  [[nodiscard]] const float* row(std::uint64_t bits) const noexcept {
    return values_.data() + (bits & mask_);
  }

 private:
  std::vector<float> values_;
  std::size_t mask_ = 0;
};

}  // namespace radar_extract::sim::detail
