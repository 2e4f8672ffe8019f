// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <radar_extract/error.hpp>

namespace radar_extract::eval {

/// @brief Summary of a sample: count, mean, standard deviation, min, median, p95, max.
struct summary {
  std::size_t count = 0;
  double mean = 0.0;
  double stddev = 0.0;  ///< population standard deviation (divides by count)
  double min = 0.0;
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
};

/// @brief The q-quantile (0 <= q <= 1) of sorted values by linear interpolation between
/// closest ranks (numpy's default `linear` method): position q (n - 1).
[[nodiscard]] inline double quantile_sorted(std::span<const double> sorted, double q) {
  if (sorted.empty()) throw input_error("eval::quantile_sorted", "no values");
  if (!(q >= 0.0 && q <= 1.0)) throw input_error("eval::quantile_sorted", "q must be in [0, 1]");
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double f = pos - static_cast<double>(lo);
  return sorted[lo] + f * (sorted[hi] - sorted[lo]);
}

/// @brief Summarises values; an empty sample gives count 0 and zeros. Non-finite values are
/// bad input (a NaN runtime or point count is a bug upstream): `input_error`.
[[nodiscard]] inline summary summarize(std::span<const double> values) {
  summary s;
  if (values.empty()) return s;
  std::vector<double> v(values.begin(), values.end());
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw input_error("eval::summarize", "value " + std::to_string(i) + " is not finite");
  std::sort(v.begin(), v.end());
  s.count = v.size();
  double sum = 0.0;
  for (const double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double sq = 0.0;
  for (const double x : v) sq += (x - s.mean) * (x - s.mean);
  s.stddev = std::sqrt(sq / static_cast<double>(v.size()));
  s.min = v.front();
  s.max = v.back();
  s.median = quantile_sorted(v, 0.5);
  s.p95 = quantile_sorted(v, 0.95);
  return s;
}

/// Summary of integer counts (for example points per scan).
[[nodiscard]] inline summary summarize_counts(std::span<const std::size_t> counts) {
  std::vector<double> v(counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i) v[i] = static_cast<double>(counts[i]);
  return summarize(v);
}

}  // namespace radar_extract::eval
