// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/tuning_sweep.hpp>

namespace radar_extract::eval {

/// @brief One tuned parameter of the paper's protocol: a coarse grid, then `fine_count`
/// values spanning the coarse neighbours of the best coarse value.
struct tuning_axis {
  std::string name;
  std::vector<double> coarse;  ///< ascending
  std::size_t fine_count = 5;  ///< values of the fine stage (the best coarse value among them)
  bool integer = false;        ///< whole-number parameter: fine values are rounded, deduplicated
};

/// The coarse stage's sweep axes.
[[nodiscard]] inline std::vector<parameter_axis> coarse_axes(std::span<const tuning_axis> axes) {
  std::vector<parameter_axis> out;
  for (const auto& a : axes) {
    if (a.coarse.empty()) throw input_error("tuning axis " + a.name, "has no coarse values");
    if (!std::is_sorted(a.coarse.begin(), a.coarse.end()))
      throw input_error("tuning axis " + a.name, "coarse values must be ascending");
    out.push_back({a.name, a.coarse});
  }
  return out;
}

/// @brief The fine values of `axis` around `best` (one of its coarse values): `fine_count`
/// evenly spaced values from the coarse value below `best` to the one above (`best` itself at
/// the ends of the grid), always containing `best`; rounded and deduplicated for integers.
[[nodiscard]] inline std::vector<double> fine_values(const tuning_axis& axis, double best) {
  const auto& c = axis.coarse;
  const auto it = std::find(c.begin(), c.end(), best);
  if (it == c.end())
    throw input_error("tuning axis " + axis.name, "the best value is not a coarse value");
  const std::size_t i = static_cast<std::size_t>(it - c.begin());
  const double lo = i > 0 ? c[i - 1] : best, hi = i + 1 < c.size() ? c[i + 1] : best;
  std::vector<double> v = lo == hi ? std::vector<double>{best}
                                   : linspace(lo, hi, std::max<std::size_t>(axis.fine_count, 2));
  v.push_back(best);
  if (axis.integer)
    for (double& x : v) x = std::round(x);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

/// The fine stage's sweep axes around the coarse stage's best point.
[[nodiscard]] inline std::vector<parameter_axis> fine_axes(std::span<const tuning_axis> axes,
                                                           const parameter_point& best) {
  std::vector<parameter_axis> out;
  for (const auto& a : axes) out.push_back({a.name, fine_values(a, best.at(a.name))});
  return out;
}

/// Every point of a full grid over `axes`, first axis slowest (the order `grid_sweep` uses).
[[nodiscard]] inline std::vector<parameter_point> grid_points(
    std::span<const parameter_axis> axes) {
  std::vector<parameter_point> pts;
  if (axes.empty()) return pts;
  std::vector<std::size_t> idx(axes.size(), 0);
  std::size_t total = 1;
  for (const auto& a : axes) total *= a.values.size();
  for (std::size_t n = 0; n < total; ++n) {
    parameter_point p;
    for (std::size_t k = 0; k < axes.size(); ++k) {
      p.names.push_back(axes[k].name);
      p.values.push_back(axes[k].values[idx[k]]);
    }
    pts.push_back(std::move(p));
    for (std::size_t k = axes.size(); k-- > 0;) {
      if (++idx[k] < axes[k].values.size()) break;
      idx[k] = 0;
    }
  }
  return pts;
}

}  // namespace radar_extract::eval
