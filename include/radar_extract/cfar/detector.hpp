// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>

#include <radar_extract/cfar/affine_threshold.hpp>
#include <radar_extract/cfar/cell_average.hpp>
#include <radar_extract/cfar/concepts.hpp>
#include <radar_extract/cfar/detail/authors_power.hpp>
#include <radar_extract/cfar/detail/block_sums.hpp>
#include <radar_extract/cfar/detail/count_below.hpp>
#include <radar_extract/cfar/detail/decide_linear.hpp>
#include <radar_extract/cfar/detail/order_prescreen.hpp>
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
    const std::size_t bins = scan.bin_count;
    const std::span<cell_state> state(ws.state.data(), cuts.size());
    // Rows are processed in blocks so that the running sums of several azimuths advance
    // together: each row's sum is a serial chain of adds, and interleaving independent
    // rows hides its latency while keeping every row's operations (and result) unchanged.
    constexpr std::size_t block = detail::workspace::rows;
    constexpr bool ranked_bytes = RankedEstimator<Estimator> && !RowEstimator<Estimator> &&
                                  !RunningSumEstimator<Estimator> &&
                                  std::is_same_v<Sample, std::uint8_t> && Law::is_monotone;
    detail::order_prescreen screen;
    // The ranked path decides from the bytes alone. A grouping that reads the power of
    // detected cells only gets it from ranked_row, which stores it for the cells it decides
    // exactly: the row's conversion is skipped unless an early decision (which stores
    // nothing) may be `detected`.
    constexpr bool detected_power_only = requires { requires Grouping::reads_detected_power_only; };
    bool convert = true;
    if constexpr (ranked_bytes) {
      screen = make_prescreen(rule, Law::table(), estimator.ranks(2 * w.cells, mode));
      if constexpr (authors_tie_policy) {
        if (authors_ties()) leave_authors_ties_to_exact_path(screen, rule, Law::table());
      }
      convert =
          !(detected_power_only && screen.uniform && screen.uniform_state != cell_state::detected);
    }
    for (std::size_t a0 = 0; a0 < scan.azimuth_count; a0 += block) {
      const std::size_t nb = std::min(block, scan.azimuth_count - a0);
      for (std::size_t r = 0; r < nb && convert; ++r) {
        const std::span<const Sample> row = scan.row(a0 + r);
        double* power = ws.power.data() + r * bins;
        if constexpr (std::is_same_v<Sample, std::uint8_t>) {
          const double* table = Law::table().data();
          const std::uint8_t* in = row.data();
          std::size_t j = lo;
          for (; j + 4 <= hi; j += 4) {  // four independent loads per step
            const double p0 = table[in[j]];
            const double p1 = table[in[j + 1]];
            const double p2 = table[in[j + 2]];
            const double p3 = table[in[j + 3]];
            power[j] = p0;
            power[j + 1] = p1;
            power[j + 2] = p2;
            power[j + 3] = p3;
          }
          for (; j < hi; ++j) power[j] = table[in[j]];
        } else {
          for (std::size_t j = lo; j < hi; ++j) power[j] = law.power(static_cast<double>(row[j]));
        }
      }
      constexpr bool plain_sums =
          RunningSumEstimator<Estimator> && !RowEstimator<Estimator> && !requires {
        requires Estimator::needs_squares;
      };
      constexpr bool fused = plain_sums || ranked_bytes;
      if constexpr (ranked_bytes) {
        // One row at a time: interleaving rows does not pay for histograms (measured).
        for (std::size_t r = 0; r < nb; ++r)
          ranked_row(scan, a0 + r, ws, bins, cuts, w, rule, screen, r);
      }
      if constexpr (plain_sums) {
        if (nb == block) {
          running_sums<block>(ws, bins, cuts, w, rule);
        } else {
          for (std::size_t r = 0; r < nb; ++r) running_sums<1>(ws, bins, cuts, w, rule, r);
        }
      }
      for (std::size_t r = 0; r < nb; ++r) {
        const std::size_t a = a0 + r;
        const std::span<const Sample> row = scan.row(a);
        const std::span<const double> power(ws.power.data() + r * bins, bins);
        const std::span<double> z(ws.z.data() + r * bins, cuts.size());
        // (fused paths decided their cells already, into ws.states of each row)
        const std::span<cell_state> st =
            fused ? std::span<cell_state>(ws.states.data() + r * bins, cuts.size()) : state;
        if constexpr (!fused) {
          if (!estimator_decides(row, power, cuts, w, rule, st)) {
            estimate_row(row, power, cuts, w, z, ws, rule);
            decide_cuts(rule, row, power.data(), cuts, z, w, st);
          }
        }
        const auto azimuth_index = static_cast<std::uint32_t>(a);
        grouping.group(std::span<const cell_state>(st), cuts.first, power, mode,
                       [&](double bin, std::size_t peak) {
                         out.push_back(make_point(scan.range_of_bin(bin), scan.azimuths_rad[a],
                                                  scan.timestamps_us[a], azimuth_index,
                                                  static_cast<float>(row[peak])));
                       });
      }
    }
  }

 private:
  /// Relative distance |CUT - S| below which a fast path's Z is not trusted (decide_checked).
  static constexpr double near_tie = 1e-10;

  /// As coded, an estimator with `authors_float_ties` (OS) under a scaled threshold on
  /// square-law power decides the cells near the threshold with the authors' float numerics.
  static constexpr bool authors_tie_policy = requires { requires Estimator::authors_float_ties; }
  &&std::is_same_v<Threshold, scaled_threshold>&& std::is_same_v<Law, square_law>;
  [[nodiscard]] bool authors_ties() const noexcept {
    return authors_tie_policy && mode == fidelity::as_coded;
  }

  /// True when the authors' float test may decide this cell otherwise than the exact one.
  template <class Rule>
  [[nodiscard]] static bool near_authors_tie(const Rule& rule, double cut, double z) noexcept {
    const double s = rule.level(z);
    return std::abs(cut - s) <= detail::authors_tie_band * std::max(std::abs(cut), std::abs(s));
  }

  /// The authors' decision from the samples of the CUT and of the cell holding Z.
  template <class Rule>
  [[nodiscard]] static cell_state authors_decision(const Rule& rule, float cut_sample,
                                                   float z_sample) noexcept {
    return detail::authors_exceeds_scaled(detail::authors_square_law_power(cut_sample),
                                          detail::authors_square_law_power(z_sample), rule.scale)
               ? cell_state::detected
               : cell_state::clear;
  }

  /// The pre-screen decides early on exact powers: a CUT level whose first early level `from`
  /// is an authors' near tie is moved one level up, so that cell reaches the exact path.
  /// Above the band the two tests agree (levels are 0.5 dB apart), so one step suffices.
  template <class Rule>
  static void leave_authors_ties_to_exact_path(detail::order_prescreen& p, const Rule& rule,
                                               const std::array<double, 256>& v) noexcept {
    for (std::size_t b = 0; b < 256; ++b)
      while (p.from[b] <= 255 && near_authors_tie(rule, v[b], v[p.from[b]])) ++p.from[b];
    detail::set_block_from(p);
  }

  /// Decides the CUTs of one row from their Z (`decide_checked` per cell); the linear rules
  /// take a vectorised loop with the same decisions (detail/decide_linear.hpp). (Not the
  /// estimator hook `decide_row`, which decides a row inside the estimator's last pass.)
  template <class Rule, class Sample>
  void decide_cuts(const Rule& rule, std::span<const Sample> row, const double* p, bin_span cuts,
                   std::span<const double> z, const reference_window& w,
                   std::span<cell_state> st) const {
    const bool authors = authors_ties();
    const auto per_cell = [&](std::size_t i) {
      const std::size_t j = cuts.first + i;
      if constexpr (authors_tie_policy) {
        if (authors && near_authors_tie(rule, p[j], z[i])) {
          st[i] = authors_decision_on_cells(rule, row, p, j, z[i], w);
          return;
        }
      }
      st[i] = decide_checked(rule, p, j, z[i], w);
    };
    if constexpr (std::is_same_v<Rule, scaled_threshold::bound>) {
      // (as coded OS: the authors' band is wider than near_tie; its cells go to per_cell)
      detail::decide_linear<false>({rule.scale, 0.0, false}, p + cuts.first, z.data(), cuts.size(),
                                   authors ? detail::authors_tie_band : near_tie, st.data(),
                                   per_cell);
    } else if constexpr (std::is_same_v<Rule, affine_threshold::bound>) {
      detail::decide_linear<true>({rule.scale, rule.offset, rule.skip_below_offset}, p + cuts.first,
                                  z.data(), cuts.size(), near_tie, st.data(), per_cell);
    } else {
      for (std::size_t i = 0; i < cuts.size(); ++i) per_cell(i);
    }
  }

  /// The authors' decision of CUT j whose exact Z (an order statistic) is the power of one of
  /// its reference cells: that cell's sample gives the authors' Z.
  template <class Rule, class Sample>
  [[nodiscard]] cell_state authors_decision_on_cells(const Rule& rule, std::span<const Sample> row,
                                                     const double* p, std::size_t j, double z,
                                                     const reference_window& w) const {
    const std::size_t g = w.guard;
    const std::size_t n = w.cells;
    const auto cut_sample = static_cast<float>(row[j]);
    for (std::size_t i = j - g - n; i <= j + g + n; ++i)
      if ((i < j - g || i > j + g) && p[i] == z)
        return authors_decision(rule, cut_sample, static_cast<float>(row[i]));
    return decide_checked(rule, p, j, z, w);  // (Z is always a cell's power)
  }

  /// Decides a cell whose Z came from a fast path whose rounding differs from the plain
  /// per-cell computation: when S is within 1e-10 (relative) of the CUT, the tie is settled
  /// with `estimator.estimate` on the actual cells, in the plain evaluation order (exact
  /// ties are common with 8-bit data, e.g. T = 100 is exactly 20 byte steps).
  /// `z_err` bounds the fast path's absolute error on z beyond ordinary rounding.
  template <class Rule>
  [[nodiscard]] cell_state decide_checked(const Rule& rule, const double* p, std::size_t j,
                                          double z, const reference_window& w,
                                          double z_err = 0.0) const {
    const double cut = p[j];
    if constexpr (requires { rule.level(z); }) {
      const double s = rule.level(z);
      const double scale = std::max(std::abs(cut), std::abs(s));
      const double slack = z_err > 0.0 ? std::abs(rule.level(z + z_err) - s) : 0.0;
      if (std::abs(cut - s) <= near_tie * scale + slack) {
        const std::size_t g = w.guard;
        const std::size_t n = w.cells;
        const reference_cells c{std::span<const double>(p + (j - g - n), n),
                                std::span<const double>(p + (j + g + 1), n), cut, mode};
        return rule.decide(cut, static_cast<double>(estimator.estimate(c)));
      }
    }
    return rule.decide(cut, z);
  }

  /// Exact order statistics / trimmed means of one 8-bit row from a sliding 256-level
  /// histogram (the law is monotone, so ranking bytes ranks powers).
  ///
  /// The histogram covers the whole span [j-g-n, j+g+n] (window, guard cells and CUT): two
  /// updates per step instead of four. Counting the span over-counts the window, so the
  /// cursor kept on the span's rank `first` is a *lower bound* of the window's level there,
  /// which is all the pre-screen needs to clear most CUTs. Only the remaining CUTs take the
  /// guard cells out, settle the cursor exactly on the window and compute Z exactly (a
  /// trimmed mean sums its ranks in rank order).
  template <class Sample, class Rule>
  void ranked_row(const polar_scan_view<Sample>& scan, std::size_t a, detail::workspace& ws,
                  std::size_t bins, bin_span cuts, const reference_window& w, const Rule& rule,
                  const detail::order_prescreen& screen, std::size_t row_in_block) const {
    const std::size_t g = w.guard;
    const std::size_t n = w.cells;
    const rank_range rr = estimator.ranks(2 * n, mode);
    const bool single = rr.last == rr.first + 1;
    const auto& v = Law::table();
    const std::uint8_t* b = scan.row(a).data();
    double* p = ws.power.data() + row_in_block * bins;
    cell_state* st = ws.states.data() + row_in_block * bins;
    auto& c = ws.counts[0];
    c.fill(0);
    const std::size_t j0 = cuts.first - 1;
    for (std::size_t i = j0 - g - n; i <= j0 + g + n; ++i) ++c[b[i]];
    detail::rank_cursor<false> lo;
    lo.reset(rr.first);
    lo.settle_down(c, v);
    const double denom = static_cast<double>(rr.last - rr.first);
    const std::size_t reach = g + n;  // the span of CUT j is [j - reach, j + reach]
    const std::size_t span = 2 * reach + 1;
    std::size_t at = j0;  // the histogram holds the span of CUT `at`
    // One CUT: the span slides from j - 1 to j, the bound follows, and the CUT is
    // decided early or exactly.
    const auto step = [&](std::size_t j, auto uniform_tag) {
      constexpr bool uniform = decltype(uniform_tag)::value;
      const std::uint8_t out = b[j - reach - 1];
      const std::uint8_t in = b[j + reach];
      --c[out];
      ++c[in];
      lo.on_remove(out, v);
      lo.on_add(in, v);
      lo.settle_down_with_room(c, v);
      const std::uint8_t cut_level = b[j];
      if (lo.level >= screen.from[cut_level]) {
        if constexpr (!uniform) st[j - cuts.first] = screen.state[cut_level];
        return;
      }
      for (std::size_t i = j - g; i <= j + g; ++i) {  // the window alone
        --c[b[i]];
        lo.on_remove(b[i], v);
      }
      lo.settle(c, v);
      // Ranks [first, last) summed one by one in rank order from the cursor: bit-equal to
      // the plain estimate over the sorted window (the CUT's power is v[b[j]]), so decided
      // directly.
      const double z =
          single ? v[lo.level]
                 : detail::ranked_sum(c, v, lo.level, lo.below, rr.first, rr.last) / denom;
      const double cut = v[b[j]];
      p[j] = cut;  // (the row's power may not be converted: see extract)
      cell_state decision = rule.decide(cut, z);
      if constexpr (authors_tie_policy) {
        if (single && authors_ties() && near_authors_tie(rule, cut, z))
          decision = authors_decision(rule, static_cast<float>(b[j]), static_cast<float>(lo.level));
      }
      st[j - cuts.first] = decision;
      for (std::size_t i = j - g; i <= j + g; ++i) {
        ++c[b[i]];
        lo.on_add(b[i], v);
      }
      lo.settle_down(c, v);
    };
    if (!screen.uniform) {
      for (std::size_t j = cuts.first; j < cuts.last; ++j) step(j, std::false_type{});
      return;
    }
    // With one early state for all (the usual case: `clear`), the row is filled with it
    // first and the common case stores nothing. Blocks of 16 CUTs are screened at once
    // without the histogram: when the union of their spans holds at most `first` cells
    // below `block_from[strongest CUT]`, every CUT's window has its rank `first` at or
    // above its own `from` level. The histogram skips such blocks and catches up (slides,
    // or is rebuilt after a long skip) only where a CUT needs it; the cursor keeps its
    // level and recounts the cells below it from the bytes.
    std::memset(st, static_cast<int>(screen.uniform_state), cuts.size());
    constexpr std::size_t block = detail::prescreen_block;
    const auto catch_up = [&](std::size_t to) {  // the histogram to the span of CUT `to`
      if (to == at) return;
      if (2 * (to - at) > span + 64) {
        c.fill(0);
        for (std::size_t i = to - reach; i <= to + reach; ++i) ++c[b[i]];
      } else {
        for (std::size_t k = at + 1; k <= to; ++k) {
          --c[b[k - reach - 1]];
          ++c[b[k + reach]];
        }
      }
      at = to;
      lo.below = detail::count_below(b + to - reach, span, lo.level);
      lo.settle_down(c, v);
    };
    std::size_t j = cuts.first;
    for (; j + block <= cuts.last; j += block) {
      if (detail::block_decided(screen, b, j, reach, rr.first)) continue;
      catch_up(j - 1);
      for (std::size_t k = j; k < j + block; ++k) step(k, std::true_type{});
      at = j + block - 1;
    }
    if (j < cuts.last) catch_up(j - 1);
    for (; j < cuts.last; ++j) step(j, std::true_type{});
  }

  /// The pre-screen for the ranked path; rules not known to be monotone in Z get none.
  template <class Rule>
  [[nodiscard]] static detail::order_prescreen make_prescreen(const Rule& rule,
                                                              const std::array<double, 256>& v,
                                                              rank_range ranks) {
    if constexpr (detail::monotone_rule<Rule>) {
      return detail::make_order_prescreen(rule, v, ranks.last - ranks.first);
    } else {
      detail::order_prescreen p;
      p.from.fill(256);
      p.block_from.fill(256);
      return p;
    }
  }

  /// The authors' running sums for NB rows at once (rows first_row.. of the block): start at
  /// CUT first-1, then per side one cell in and one out, `s = s + in - out`.
  template <std::size_t NB, class Rule>
  void running_sums(detail::workspace& ws, std::size_t bins, bin_span cuts,
                    const reference_window& w, const Rule& rule, std::size_t first_row = 0) const {
    const std::size_t g = w.guard;
    const std::size_t n = w.cells;
    const std::size_t j0 = cuts.first - 1;
    const double* p[NB];
    cell_state* st[NB];
    double lag[NB];
    double lead[NB];
    for (std::size_t r = 0; r < NB; ++r) {
      p[r] = ws.power.data() + (first_row + r) * bins;
      st[r] = ws.states.data() + (first_row + r) * bins;
      lag[r] = 0.0;
      lead[r] = 0.0;
      for (std::size_t i = j0 - g - n; i < j0 - g; ++i) lag[r] += p[r][i];
      for (std::size_t i = j0 + g + 1; i <= j0 + g + n; ++i) lead[r] += p[r][i];
    }
    window_sums s{0.0, 0.0, 0.0, 0.0, n, 0.0, mode};
    for (std::size_t j = cuts.first; j < cuts.last; ++j) {
      for (std::size_t r = 0; r < NB; ++r) {
        lag[r] = lag[r] + p[r][j - g - 1] - p[r][j - g - n - 1];
        lead[r] = lead[r] + p[r][j + g + n] - p[r][j + g];
      }
      for (std::size_t r = 0; r < NB; ++r) {
        s.lag = lag[r];
        s.lead = lead[r];
        s.cut = p[r][j];
        st[r][j - cuts.first] = rule.decide(p[r][j], estimator.from_sums(s));
      }
    }
  }

  /// A row estimator with `decides_rows` may decide the row itself (VI: its pre-screen settles
  /// most CUTs without Z), handing each other CUT's Z to `decide_checked`; false: declined.
  template <class Sample, class Rule>
  bool estimator_decides(std::span<const Sample> row, std::span<const double> p, bin_span cuts,
                         const reference_window& w, const Rule& rule,
                         std::span<cell_state> st) const {
    if constexpr (requires { requires RowEstimator<Estimator> && Estimator::decides_rows; }) {
      row_context ctx{p, {}, nullptr, cuts, w, mode};
      if constexpr (std::is_same_v<Sample, std::uint8_t>) {
        ctx.levels = row;
        ctx.table = &Law::table();
      }
      return estimator.decide_row(ctx, rule, st, [&](std::size_t i, double z) {
        st[i] = decide_checked(rule, p.data(), cuts.first + i, z, w);
      });
    } else {
      return false;
    }
  }

  /// Z per CUT. A row estimator taking the rule may instead give a CUT whose decision it
  /// already knows any z that yields that decision (VI's pre-screen).
  template <class Sample, class Rule>
  void estimate_row(std::span<const Sample> row, std::span<const double> p, bin_span cuts,
                    const reference_window& w, std::span<double> z, detail::workspace& ws,
                    const Rule& rule) const {
    const std::size_t g = w.guard;
    const std::size_t n = w.cells;
    if constexpr (RowEstimator<Estimator>) {
      row_context ctx{p, {}, nullptr, cuts, w, mode};
      if constexpr (std::is_same_v<Sample, std::uint8_t>) {
        ctx.levels = row;
        ctx.table = &Law::table();
      }
      if constexpr (requires { estimator.estimate_row(ctx, z, rule); }) {
        estimator.estimate_row(ctx, z, rule);
      } else {
        estimator.estimate_row(ctx, z);
      }
    } else if constexpr (RunningSumEstimator<Estimator>) {
      window_sums s{0.0, 0.0, 0.0, 0.0, n, 0.0, mode};
      if constexpr (requires { requires Estimator::needs_squares; }) {
        // Squares span 50 decades: use cancellation-free block sums (see block_sums).
        const std::size_t lo = cuts.first - g - n;
        const std::size_t hi = cuts.last + g + n;
        const detail::block_sums_and_squares sum(p, lo, hi, n, ws.pre, ws.suf, ws.pre2, ws.suf2);
        for (std::size_t j = cuts.first; j < cuts.last; ++j) {
          s.lag = sum.window(j - g - n);
          s.lead = sum.window(j + g + 1);
          s.lag_sq = sum.window_sq(j - g - n);
          s.lead_sq = sum.window_sq(j + g + 1);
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
      {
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
