// SPDX-License-Identifier: BSD-3-Clause
// Extending radar_extract::cfar:
//  1. compose a new variant from shipped policies (an OS detector with BFAR's static floor
//     that reports each run at its strongest bin);
//  2. write a new clutter estimator in a few lines (a lead-weighted cell average), with the
//     optional running-sum fast path, and check it against its own generic form;
//  3. write a new threshold rule S = T*Z + b (margin_threshold.hpp) that declares itself
//     linear, so OS gets the linear pre-screen with it, and check it against the per-cell
//     definition (tests/cfar/user_linear_rule.cpp checks it on real scans and more estimators).
// Exits non-zero if any check fails (registered with ctest).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

#include <fmt/core.h>

#include <radar_extract/cfar/run_max_grouping.hpp>
#include <radar_extract/cfar/variants.hpp>
#include <radar_extract/concepts.hpp>

#include "margin_threshold.hpp"

namespace cfar = radar_extract::cfar;

/// 1. A composed variant: order statistic + affine threshold + run-maximum grouping.
using os_with_floor = cfar::detector<cfar::order_statistic, cfar::affine_threshold,
                                     cfar::square_law, cfar::run_max_grouping>;

/// 2. A new estimator: Z = (w_lag ΣL + w_lead ΣR) / ((w_lag + w_lead) N/2).
struct weighted_average {
  double lead_weight = 2.0;  ///< weight of the leading half (the lagging half has 1)

  // generic form: any estimator needs only this
  [[nodiscard]] double estimate(const cfar::reference_cells& c) const {
    double lag = 0.0;
    double lead = 0.0;
    for (const double x : c.lag) lag += x;
    for (const double x : c.lead) lead += x;
    return (lag + lead_weight * lead) / ((1.0 + lead_weight) * static_cast<double>(c.lag.size()));
  }
  // optional refinement: O(1) per cell from the detector's running sums
  [[nodiscard]] double from_sums(const cfar::window_sums& s) const {
    return (s.lag + lead_weight * s.lead) / ((1.0 + lead_weight) * static_cast<double>(s.cells));
  }
};
static_assert(cfar::RunningSumEstimator<weighted_average>);

/// The same estimator without the refinement (forces the generic per-cell path).
struct weighted_average_generic {
  weighted_average inner;
  [[nodiscard]] double estimate(const cfar::reference_cells& c) const { return inner.estimate(c); }
};
static_assert(cfar::ClutterEstimator<weighted_average_generic> &&
              !cfar::RunningSumEstimator<weighted_average_generic>);

using weighted_cfar = cfar::detector<weighted_average>;
static_assert(radar_extract::Extractor<weighted_cfar, std::uint8_t> &&
              radar_extract::Extractor<os_with_floor, float>);

/// 3. OS with the user's linear rule, and its per-cell definition.
using os_margin = cfar::detector<cfar::order_statistic, example::margin_threshold>;
using os_margin_definition =
    cfar::detector<example::per_cell<cfar::order_statistic>, example::opaque_margin_threshold>;
static_assert(cfar::LinearRule<cfar::bound_rule_t<example::margin_threshold, cfar::square_law>> &&
              cfar::MonotoneRule<cfar::bound_rule_t<example::margin_threshold, cfar::square_law>>);
static_assert(
    !cfar::MonotoneRule<cfar::bound_rule_t<example::opaque_margin_threshold, cfar::square_law>> &&
    !cfar::RankedEstimator<example::per_cell<cfar::order_statistic>>);

/// Milliseconds per call of `f` (best of 3).
template <class F>
double best_ms(F&& f) {
  double best = 1e300;
  for (int r = 0; r < 3; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const std::chrono::duration<double, std::milli> dt = std::chrono::steady_clock::now() - t0;
    best = std::min(best, dt.count());
  }
  return best;
}

int main(int argc, char** argv) {
  // No options: an argument is a mistake to report (--help included), not one to ignore.
  if (argc > 1) {
    fmt::print(stderr,
               "custom_cfar: takes no arguments (got '{}'); it checks itself on a synthetic scan\n",
               argv[1]);
    return 2;
  }
  // A synthetic scan: noise around byte 60, one 3-bin target per azimuth at bin 700 + a.
  radar_extract::polar_scan<std::uint8_t> scan(16, 1500, 0.05, 0.0);
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(60.0, 4.0);
  for (std::size_t a = 0; a < scan.azimuth_count(); ++a) {
    scan.timestamps_us()[a] = static_cast<std::int64_t>(a) * 625;
    for (std::size_t j = 0; j < scan.bin_count(); ++j)
      scan.at(a, j) = static_cast<std::uint8_t>(std::clamp(noise(rng), 0.0, 255.0));
    for (std::size_t j = 700 + a; j < 703 + a; ++j) scan.at(a, j) = 130;
    scan.at(a, 701 + a) = 140;
  }
  int failures = 0;
  const auto expect = [&failures](bool ok, const char* what) {
    fmt::print("{}: {}\n", ok ? "ok  " : "FAIL", what);
    failures += ok ? 0 : 1;
  };

  const os_with_floor os{.estimator = {.k = 75},
                         .threshold = {.scale = 100.0, .offset_db = 40.0},
                         .mode = cfar::fidelity::paper};
  const auto os_points = radar_extract::extract(os, scan.view());
  bool at_peaks = os_points.size() == scan.azimuth_count();
  for (const auto& p : os_points)
    at_peaks = at_peaks && std::abs(p.range_m - (701.0 + p.azimuth_index) * 0.05) < 1e-9 &&
               p.intensity == 140.0F;
  expect(at_peaks, "composed OS + floor + run-maximum finds every target at its peak bin");

  const weighted_cfar fast{.estimator = {.lead_weight = 3.0}, .threshold = {.scale = 200.0}};
  const cfar::detector<weighted_average_generic> generic{
      .estimator = {.inner = {.lead_weight = 3.0}}, .threshold = {.scale = 200.0}};
  const auto a = radar_extract::extract(fast, scan.view());
  const auto b = radar_extract::extract(generic, scan.view());
  bool same = a.size() == b.size() && !a.empty();
  for (std::size_t i = 0; same && i < a.size(); ++i)
    same = a[i].azimuth_index == b[i].azimuth_index && std::abs(a[i].range_m - b[i].range_m) < 1e-9;
  expect(same, "new estimator: running-sum fast path equals its generic form");
  fmt::print("composed variant: {} points; weighted average: {} points\n", os_points.size(),
             a.size());

  // b = 10^5.5 in square-law power is the power of byte 55, just under the noise floor
  const example::margin_threshold margin{.scale = 8.0, .margin = 3.16e5};
  const os_margin os_fast{.estimator = {.k = 50}, .threshold = margin};
  const os_margin_definition os_def{.estimator = {.inner = {.k = 50}},
                                    .threshold = {.inner = margin}};
  radar_extract::point_cloud fast_points;
  radar_extract::point_cloud def_points;
  const double fast_ms =
      best_ms([&] { fast_points = radar_extract::extract(os_fast, scan.view()); });
  const double def_ms = best_ms([&] { def_points = radar_extract::extract(os_def, scan.view()); });
  bool equal = fast_points.size() == def_points.size() && !fast_points.empty();
  for (std::size_t i = 0; equal && i < fast_points.size(); ++i)
    equal = fast_points[i].azimuth_index == def_points[i].azimuth_index &&
            fast_points[i].range_m == def_points[i].range_m &&
            fast_points[i].intensity == def_points[i].intensity;
  expect(equal, "user rule T*Z + b: OS's linear fast path equals the per-cell definition");
  fmt::print("user linear rule with OS: {} points, {:.2f} ms fast path vs {:.2f} ms per cell\n",
             fast_points.size(), fast_ms, def_ms);
  return failures == 0 ? 0 : 1;
}
