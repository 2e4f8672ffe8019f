// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>

namespace radar_extract::eval {

/// @brief One swept parameter: a name and the values to try.
struct parameter_axis {
  std::string name;
  std::vector<double> values;
};

/// @brief One grid point: parameter names and values, in the axes' order.
struct parameter_point {
  std::vector<std::string> names;
  std::vector<double> values;

  /// The value of parameter `name`; `input_error` naming it if there is none.
  [[nodiscard]] double at(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return values[i];
    throw input_error("eval::parameter_point::at(" + name + ")", "no such swept parameter");
  }
  /// "name=value,name=value" (the form the extractor registry's key=value parser takes).
  [[nodiscard]] std::string to_string() const {
    std::string s;
    for (std::size_t i = 0; i < names.size(); ++i) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", values[i]);
      s += (i ? "," : "") + names[i] + "=" + buf;
    }
    return s;
  }
};

/// Whether lower or higher scores are better.
enum class sweep_goal { minimize, maximize };

/// @brief The scores of every grid point and the best one.
struct sweep_result {
  std::vector<std::string> names;       ///< the axes' names
  std::vector<parameter_point> points;  ///< every grid point, first axis slowest
  std::vector<double> scores;           ///< one per point; NaN = the run failed
  std::size_t best = 0;                 ///< index of the best finite score
  bool has_best = false;                ///< false when every score was non-finite

  /// The best point (throws `input_error` when no run succeeded).
  [[nodiscard]] const parameter_point& best_point() const {
    if (!has_best) throw input_error("eval::sweep_result", "no grid point produced a finite score");
    return points[best];
  }
  /// The best score.
  [[nodiscard]] double best_score() const {
    static_cast<void>(best_point());  // throws when there is none
    return scores[best];
  }

  /// The table as CSV: one column per parameter, then `score_name`.
  [[nodiscard]] std::string to_csv(const std::string& score_name = "score") const {
    std::string s;
    for (const auto& n : names) s += n + ",";
    s += score_name + "\n";
    for (std::size_t i = 0; i < points.size(); ++i) {
      for (const double v : points[i].values) s += number(v) + ",";
      s += number(scores[i]) + "\n";
    }
    return s;
  }
  /// The table as Markdown, the best row in bold.
  [[nodiscard]] std::string to_markdown(const std::string& score_name = "score") const {
    std::string s = "|";
    for (const auto& n : names) s += " " + n + " |";
    s += " " + score_name + " |\n|";
    for (std::size_t i = 0; i <= names.size(); ++i) s += "---|";
    s += "\n";
    for (std::size_t i = 0; i < points.size(); ++i) {
      const bool b = has_best && i == best;
      s += "|";
      for (const double v : points[i].values)
        s += " " + (b ? "**" + number(v) + "**" : number(v)) + " |";
      s += " " + (b ? "**" + number(scores[i]) + "**" : number(scores[i])) + " |\n";
    }
    return s;
  }

 private:
  [[nodiscard]] static std::string number(double v) {
    if (!std::isfinite(v)) return "failed";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
  }
};

/// @brief Full grid sweep: calls `score(point)` for every combination of the axes' values
/// (first axis slowest), records the scores and picks the best finite one (ties: the first).
/// A score that throws or returns NaN/inf marks that point failed; it is never the best.
/// `progress(i, n, point, score)` is called after each point when given.
template <class Score>
[[nodiscard]] sweep_result grid_sweep(
    std::span<const parameter_axis> axes, Score&& score, sweep_goal goal = sweep_goal::minimize,
    const std::function<void(std::size_t, std::size_t, const parameter_point&, double)>& progress =
        {}) {
  sweep_result r;
  std::size_t total = 1;
  for (const auto& a : axes) {
    if (a.values.empty())
      throw input_error("eval::grid_sweep: axis " + a.name, "has no values to try");
    r.names.push_back(a.name);
    total *= a.values.size();
  }
  if (axes.empty()) total = 0;
  std::vector<std::size_t> idx(axes.size(), 0);
  for (std::size_t n = 0; n < total; ++n) {
    parameter_point p;
    p.names = r.names;
    for (std::size_t k = 0; k < axes.size(); ++k) p.values.push_back(axes[k].values[idx[k]]);
    double s = std::numeric_limits<double>::quiet_NaN();
    try {
      s = static_cast<double>(score(std::as_const(p)));
    } catch (const std::exception&) {
      s = std::numeric_limits<double>::quiet_NaN();
    }
    if (!std::isfinite(s)) s = std::numeric_limits<double>::quiet_NaN();
    if (std::isfinite(s)) {
      const bool better = !r.has_best || (goal == sweep_goal::minimize ? s < r.scores[r.best]
                                                                       : s > r.scores[r.best]);
      if (better) {
        r.best = r.points.size();
        r.has_best = true;
      }
    }
    r.points.push_back(p);
    r.scores.push_back(s);
    if (progress) progress(n + 1, total, r.points.back(), s);
    for (std::size_t k = axes.size(); k-- > 0;) {  // odometer: last axis fastest
      if (++idx[k] < axes[k].values.size()) break;
      idx[k] = 0;
    }
  }
  return r;
}

/// `count` values evenly spaced from `lo` to `hi` inclusive (for sweep axes).
[[nodiscard]] inline std::vector<double> linspace(double lo, double hi, std::size_t count) {
  std::vector<double> v;
  if (count == 0) return v;
  if (count == 1) return {lo};
  for (std::size_t i = 0; i < count; ++i)
    v.push_back(lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(count - 1));
  return v;
}

}  // namespace radar_extract::eval
