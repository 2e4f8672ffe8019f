// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <span>

namespace radar_extract::cfar::detail {

/// Plain left-to-right double sum (the authors' loop order).
[[nodiscard]] inline double sum(std::span<const double> v) noexcept {
  double s = 0.0;
  for (const double x : v) s += x;
  return s;
}

/// Plain left-to-right sum of squares.
[[nodiscard]] inline double sum_sq(std::span<const double> v) noexcept {
  double s = 0.0;
  for (const double x : v) s += x * x;
  return s;
}

}  // namespace radar_extract::cfar::detail
