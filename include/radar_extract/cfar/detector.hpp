// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>

#include <radar_extract/cfar/cell_average.hpp>
#include <radar_extract/cfar/concepts.hpp>
#include <radar_extract/cfar/detail/block_sums.hpp>
#include <radar_extract/cfar/detail/workspace.hpp>
#include <radar_extract/cfar/detector_law.hpp>
#include <radar_extract/cfar/mean_bin_grouping.hpp>
#include <radar_extract/cfar/range_gate.hpp>
#include <radar_extract/cfar/reference_window.hpp>
#include <radar_extract/cfar/scaled_threshold.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::cfar {

/// @brief A CFAR detector composed of policies; an aggregate, so configure it with
/// designated initialisers, e.g.
/// `cfar::os_cfar{.estimator = {.k = 50}, .threshold = {.scale = 120}}`.
///
/// Per azimuth: samples -> power (Law), Z per CUT (Estimator), cell state (Threshold),
/// points (Grouping) for the CUT bins chosen by the Gate. Each point has its azimuth's
/// timestamp and encoder angle, range `bin * resolution + offset`, and intensity = the
/// sample at the strongest bin of its run. `mode` selects the paper or the as-coded
/// definition of every policy (see docs/cfar.md).
///
/// Thread safety: `extract` is const and uses per-thread scratch buffers, so one detector
/// may run on several threads at once; no allocation happens per azimuth.
template <ClutterEstimator Estimator, class Threshold = scaled_threshold,
          DetectorLaw Law = square_law, PeakGrouping Grouping = mean_bin_grouping,
          Window Win = reference_window, RangeGate Gate = range_gate>
  requires ThresholdRule<Threshold, Law>
struct detector {
  Estimator estimator{};               ///< clutter estimator Z
  Threshold threshold{};               ///< threshold rule S(Z)
  Win window{};                        ///< guard and reference cells
  Gate gate{};                         ///< range gate in metres
  Law law{};                           ///< detector law (power domain)
  Grouping grouping{};                 ///< detections -> points
  fidelity mode = fidelity::as_coded;  ///< paper or as-coded definitions

  /// The window the estimator actually uses (as coded, OS and TM drop the guard cells).
  [[nodiscard]] reference_window effective_window() const noexcept {
    reference_window w{window.guard, window.cells};
    if constexpr (requires { estimator.guard(w, mode); }) w.guard = estimator.guard(w, mode);
    return w;
  }

  /// Throws input_error naming the first bad parameter.
  void check() const {
    const reference_window w = effective_window();
    if (w.cells == 0)
      throw input_error("cfar::detector::window.cells", "needs at least one reference cell");
    if constexpr (requires { estimator.validate(w, mode); }) estimator.validate(w, mode);
    if (!(gate.min_range_m <= gate.max_range_m))
      throw input_error("cfar::detector::gate", "min_range_m must not exceed max_range_m");
  }

  /// Appends the detections of `scan` to `out`.
  template <ScanSample Sample>
  void extract(const polar_scan_view<Sample>& scan, point_cloud& out) const {
    check();
    validate(scan, "cfar::detector input scan");
    const reference_window w = effective_window();
    const bin_span cuts =
        gate.columns(mode, scan.range_resolution, scan.range_offset, scan.bin_count, w.reach());
    if (cuts.empty()) return;
    detail::workspace& ws = detail::thread_workspace();
    ws.ensure(scan.bin_count);
    const auto rule = threshold.bind(law, mode);
    const std::size_t lo = cuts.first - 1 - w.reach();
    const std::size_t hi = cuts.last + w.reach();
    const std::span<double> power(ws.power.data(), scan.bin_count);
    const std::span<double> z(ws.z.data(), cuts.size());
    const std::span<cell_state> state(ws.state.data(), cuts.size());
    for (std::size_t a = 0; a < scan.azimuth_count; ++a) {
      const std::span<const Sample> row = scan.row(a);
      if constexpr (std::is_same_v<Sample, std::uint8_t>) {
        const auto& table = Law::table();
        for (std::size_t j = lo; j < hi; ++j) power[j] = table[row[j]];
      } else {
        for (std::size_t j = lo; j < hi; ++j) power[j] = law.power(static_cast<double>(row[j]));
      }
      estimate_row(row, power, cuts, w, z, ws);
      for (std::size_t i = 0; i < cuts.size(); ++i)
        state[i] = rule.decide(power[cuts.first + i], z[i]);
      const auto azimuth_index = static_cast<std::uint32_t>(a);
      grouping.group(std::span<const cell_state>(state), cuts.first, std::span<const double>(power),
                     mode, [&](double bin, std::size_t peak) {
                       out.push_back(make_point(scan.range_of_bin(bin), scan.azimuths_rad[a],
                                                scan.timestamps_us[a], azimuth_index,
                                                static_cast<float>(row[peak])));
                     });
    }
  }

 private:
  template <class Sample>
  void estimate_row(std::span<const Sample> row, std::span<const double> p, bin_span cuts,
                    const reference_window& w, std::span<double> z, detail::workspace& ws) const {
    const std::size_t g = w.guard;
    const std::size_t n = w.cells;
    if constexpr (RowEstimator<Estimator>) {
      row_context ctx{p, {}, nullptr, cuts, w, mode};
      if constexpr (std::is_same_v<Sample, std::uint8_t>) {
        ctx.levels = row;
        ctx.table = &Law::table();
      }
      estimator.estimate_row(ctx, z);
    } else if constexpr (RunningSumEstimator<Estimator>) {
      window_sums s{0.0, 0.0, 0.0, 0.0, n, 0.0, mode};
      if constexpr (requires { requires Estimator::needs_squares; }) {
        // Squares span 50 decades: use cancellation-free block sums (see block_sums).
        const std::size_t lo = cuts.first - g - n;
        const std::size_t hi = cuts.last + g + n;
        for (std::size_t i = lo; i < hi; ++i) ws.aux[i] = p[i] * p[i];
        const detail::block_sums sum(p, lo, hi, n, ws.pre, ws.suf);
        const detail::block_sums sum_sq(ws.aux, lo, hi, n, ws.pre2, ws.suf2);
        for (std::size_t j = cuts.first; j < cuts.last; ++j) {
          s.lag = sum.window(j - g - n);
          s.lead = sum.window(j + g + 1);
          s.lag_sq = sum_sq.window(j - g - n);
          s.lead_sq = sum_sq.window(j + g + 1);
          s.cut = p[j];
          z[j - cuts.first] = estimator.from_sums(s);
        }
      } else {
        // The authors' running sums: start at CUT first-1, then one cell in, one out per side.
        const std::size_t j0 = cuts.first - 1;
        for (std::size_t i = j0 - g - n; i < j0 - g; ++i) s.lag += p[i];
        for (std::size_t i = j0 + g + 1; i <= j0 + g + n; ++i) s.lead += p[i];
        for (std::size_t j = cuts.first; j < cuts.last; ++j) {
          s.lag = s.lag + p[j - g - 1] - p[j - g - n - 1];
          s.lead = s.lead + p[j + g + n] - p[j + g];
          s.cut = p[j];
          z[j - cuts.first] = estimator.from_sums(s);
        }
      }
    } else if constexpr (RankedEstimator<Estimator>) {
      const rank_range r = estimator.ranks(2 * n, mode);
      if constexpr (std::is_same_v<Sample, std::uint8_t> && Law::is_monotone) {
        // Exact: the law is monotone, so ranking bytes ranks powers.
        auto& h = ws.hist;
        const auto& table = Law::table();
        h.reset(r.first);
        const std::size_t j0 = cuts.first - 1;
        for (std::size_t i = j0 - g - n; i < j0 - g; ++i) h.add(row[i]);
        for (std::size_t i = j0 + g + 1; i <= j0 + g + n; ++i) h.add(row[i]);
        const bool single = r.last == r.first + 1;
        for (std::size_t j = cuts.first; j < cuts.last; ++j) {
          h.remove(row[j - g - n - 1]);
          h.add(row[j - g - 1]);
          h.remove(row[j + g]);
          h.add(row[j + g + n]);
          h.settle();
          z[j - cuts.first] = single ? table[h.level] : h.mean_to(r.last, table);
        }
      } else {
        // Exact for any sample type: a sorted sliding window.
        auto& v = ws.sorted;
        v.clear();
        const std::size_t j0 = cuts.first - 1;
        for (std::size_t i = j0 - g - n; i < j0 - g; ++i) v.push_back(p[i]);
        for (std::size_t i = j0 + g + 1; i <= j0 + g + n; ++i) v.push_back(p[i]);
        std::sort(v.begin(), v.end());
        const auto erase_one = [&v](double x) { v.erase(std::lower_bound(v.begin(), v.end(), x)); };
        const auto insert_one = [&v](double x) {
          v.insert(std::upper_bound(v.begin(), v.end(), x), x);
        };
        for (std::size_t j = cuts.first; j < cuts.last; ++j) {
          erase_one(p[j - g - n - 1]);
          insert_one(p[j - g - 1]);
          erase_one(p[j + g]);
          insert_one(p[j + g + n]);
          double s = 0.0;
          for (std::size_t i = r.first; i < r.last; ++i) s += v[i];
          z[j - cuts.first] =
              r.last == r.first + 1 ? v[r.first] : s / static_cast<double>(r.last - r.first);
        }
      }
    } else {
      for (std::size_t j = cuts.first; j < cuts.last; ++j) {
        const reference_cells c{p.subspan(j - g - n, n), p.subspan(j + g + 1, n), p[j], mode};
        z[j - cuts.first] = static_cast<double>(estimator.estimate(c));
      }
    }
  }
};

}  // namespace radar_extract::cfar
