// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace radar_extract::extractors::detail {

/// Length of Cen 2018's range kernel as coded: `int(6*sigma)`, made odd (vtr3 passes it to
/// cv::GaussianBlur as ksize; about 6*sigma+1 taps).
[[nodiscard]] inline std::size_t gaussian_kernel_size(double sigma) noexcept {
  auto n = static_cast<std::size_t>(sigma * 2.0 * 3.0);
  if (n % 2 == 0) ++n;
  return n;
}

/// Normalised Gaussian weights `exp(-x^2 / (2 sigma^2))`, x = i - (n-1)/2, in double (as
/// cv::getGaussianKernel computes them before storing).
[[nodiscard]] inline std::vector<double> gaussian_kernel(double sigma) {
  const std::size_t n = gaussian_kernel_size(sigma);
  std::vector<double> w(n);
  const double half = static_cast<double>(n - 1) * 0.5;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) - half;
    w[i] = std::exp(-0.5 * x * x / (sigma * sigma));
    sum += w[i];
  }
  for (double& v : w) v /= sum;
  return w;
}

/// BORDER_REFLECT_101 index into [0, n) (n >= 1): -1 -> 1, n -> n-2; repeats for far indices.
[[nodiscard]] inline std::size_t reflect_101(std::ptrdiff_t i, std::size_t n) noexcept {
  const auto m = static_cast<std::ptrdiff_t>(n);
  if (m == 1) return 0;
  const std::ptrdiff_t period = 2 * (m - 1);
  i %= period;
  if (i < 0) i += period;
  return static_cast<std::size_t>(i < m ? i : period - i);
}

}  // namespace radar_extract::extractors::detail
