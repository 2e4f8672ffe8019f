// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <span>
#include <utility>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/fidelity.hpp>
#include <radar_extract/cfar/linear_form.hpp>
#include <radar_extract/cfar/range_gate.hpp>
#include <radar_extract/cfar/reference_cells.hpp>
#include <radar_extract/cfar/reference_window.hpp>
#include <radar_extract/cfar/row_context.hpp>

/// Role concepts of the CFAR layer. A `cfar::detector` is composed of one model of each.
namespace radar_extract::cfar {

/// Window: guard and reference cells per side (lagging and leading halves of `cells` each).
template <class W>
concept Window = std::copyable<W> && requires(const W& w) {
  { w.guard } -> std::convertible_to<std::size_t>;
  { w.cells } -> std::convertible_to<std::size_t>;
  { w.reach() } -> std::convertible_to<std::size_t>;
};

/// ClutterEstimator: the clutter power Z of one CUT from its reference cells. This generic
/// form is always correct and is the definition every fast path must reproduce; the named
/// hooks below are optional members that unlock faster strategies (docs/cfar.md lists which
/// strategy runs for which hooks).
template <class E>
concept ClutterEstimator = std::copyable<E> && requires(const E& e, const reference_cells& c) {
  { e.estimate(c) } -> std::convertible_to<double>;
};

/// Hook: `validate(const reference_window&, fidelity)` throws input_error for bad parameters
/// (called by `detector::check`). Any policy may have it; estimators do.
template <class P>
concept ValidatesWindow = requires(const P& p, const reference_window& w, fidelity m) {
  p.validate(w, m);
};

/// Hook: `guard(const reference_window&, fidelity) -> std::size_t`, the guard the estimator
/// actually uses (as coded, OS and TM ignore the guard parameter).
template <class E>
concept ChoosesGuard = requires(const E& e, const reference_window& w, fidelity m) {
  { e.guard(w, m) } -> std::convertible_to<std::size_t>;
};

/// Refinement: Z from the two half-window sums, `from_sums(window_sums)`, which the detector
/// keeps as O(1) running sums (the authors' order of additions).
template <class E>
concept RunningSumEstimator = ClutterEstimator<E> && requires(const E& e, const window_sums& s) {
  { e.from_sums(s) } -> std::convertible_to<double>;
};

/// Refinement: `from_sums(s)` is exactly `combine(s.lag, s.lead) / divisor(s.cells)` in
/// double arithmetic, with `static constexpr half_sums combined` naming the combination
/// (std::max / std::min for greater / smaller) and `divisor(std::size_t) -> double`. Lets the
/// running sums multiply by T / divisor under a LinearRule and decide the cells near the
/// threshold with `from_sums` itself (detail/running_sum_rows.hpp).
template <class E>
concept DividedSumEstimator = RunningSumEstimator<E> && requires(const E& e, std::size_t n) {
  { E::combined } -> std::convertible_to<half_sums>;
  { e.divisor(n) } -> std::same_as<double>;
};

/// Refinement: `from_sums` also reads the sums of squares; the declaration
/// `static constexpr bool needs_squares = true` opts in. Squares span 50 decades, so the
/// detector gives them from cancellation-free block sums instead of running sums (VI).
template <class E>
concept SquareSumEstimator = RunningSumEstimator<E> && requires {
  requires E::needs_squares;
};

/// Refinement: Z is the mean of the ascending-sorted reference cells with ranks in
/// `ranks(N, mode)` (OS: one rank; TM: the trimmed middle). 8-bit scans use an exact sliding
/// 256-level histogram (with a MonotoneLaw), float scans a sorted sliding window.
template <class E>
concept RankedEstimator = ClutterEstimator<E> && requires(const E& e, std::size_t n, fidelity m) {
  { e.ranks(n, m) } -> std::same_as<rank_range>;
};

/// Refinement: `estimate_row(const row_context&, std::span<double> z)` fills Z for every
/// CUT of a row itself (its own fast path: MSCA, IS, VI). It must give the Z of `estimate`,
/// or a Z that decides every CUT the same way after the detector's near-tie re-check.
template <class E>
concept RowEstimator = ClutterEstimator<E> &&
    requires(const E& e, const row_context& r, std::span<double> z) {
  e.estimate_row(r, z);
};

/// Hook of a RowEstimator: `estimate_row(r, z, rule)` with the detector's bound rule, called
/// instead of `estimate_row(r, z)`. A CUT whose decision the estimator already knows may get
/// any z that `rule` decides the same way (VI: a lower bound of Z for CUTs that cannot be
/// detected); the detector then decides every CUT from z as usual.
template <class E, class Rule>
concept RuleAwareRowEstimator = RowEstimator<E> &&
    requires(const E& e, const row_context& r, std::span<double> z, const Rule& rule) {
  e.estimate_row(r, z, rule);
};

/// Hook of a RowEstimator, declared by `static constexpr bool decides_rows = true`:
/// `bool decide_row(r, rule, std::span<cell_state> states, decide)` writes every CUT's state
/// itself, calling `decide(i, Z)` (the detector's per-cell decision with the near-tie
/// re-check) for each CUT i it does not settle; returning false declines the row (for this
/// rule or these values), which then takes `estimate_row` and the decide loop. It must give
/// exactly the states of the plain per-cell definition.
template <class E, class Rule>
concept RowDecidingEstimator = RowEstimator<E> && requires {
  requires E::decides_rows;
} && requires(const E& e, const row_context& r, const Rule& rule, std::span<cell_state> s) {
  {
    e.decide_row(r, rule, s, [](std::size_t, double) {})
    } -> std::same_as<bool>;
};

/// Hook, declared by `static constexpr bool authors_float_ties = true` (OS): as coded, with
/// `scaled_threshold` on `square_law`, the cells within detail::authors_tie_band of the
/// threshold are decided with the authors' float numerics (detail/authors_power.hpp). This is
/// a fidelity of the authors' one configuration, not a fast path, so it is keyed on those two
/// shipped types by design: no other rule or law reproduces their float arithmetic.
template <class E>
concept AuthorsFloatTies = ClutterEstimator<E> && requires {
  requires E::authors_float_ties;
};

/// DetectorLaw: byte-scale sample -> detector power, plus a 256-entry table for 8-bit scans.
template <class L>
concept DetectorLaw = std::copyable<L> && requires(const L& l, double b) {
  { l.power(b) } -> std::convertible_to<double>;
  { L::table() } -> std::convertible_to<const std::array<double, 256>&>;
};

/// Refinement, declared by `static constexpr bool is_monotone = true`: power is
/// non-decreasing in the sample, so ranking bytes ranks powers (the 8-bit histogram paths).
template <class L>
concept MonotoneLaw = DetectorLaw<L> && requires {
  requires L::is_monotone;
};

/// ThresholdRule: bound once per scan to the law and fidelity (`bind`), then decides each
/// cell from its power and Z (`S = T*Z`, `S = T*Z + b`, ...).
template <class R, class Law>
concept ThresholdRule = std::copyable<R> && requires(const R& r, const Law& law, fidelity m) {
  { r.bind(law, m).decide(1.0, 1.0) } -> std::same_as<cell_state>;
};

/// The bound rule of threshold rule R on law Law (what the detector decides with).
template <class R, class Law>
using bound_rule_t =
    decltype(std::declval<const R&>().bind(std::declval<const Law&>(), fidelity::as_coded));

/// A bound rule: decides one cell from its power and Z.
template <class B>
concept BoundRule = std::copyable<B> && requires(const B& b, double cut, double z) {
  { b.decide(cut, z) } -> std::same_as<cell_state>;
};

/// Hook of a bound rule: `level(z)`, the threshold S for clutter z, which lets the detector
/// spot near ties of a fast path's Z and re-decide them on the cells.
template <class B>
concept LevelRule = BoundRule<B> && requires(const B& b, double z) {
  { b.level(z) } -> std::convertible_to<double>;
};

/// Hook of a bound rule: `linear() -> linear_form`, declaring that `decide` is exactly
/// `S = scale*Z + offset` (cfar/linear_form.hpp). Unlocks the vectorised decide loop, the
/// OS/TM and VI pre-screens and VI's row decision; S for near ties comes from the form when
/// the rule has no `level`.
template <class B>
concept LinearRule = BoundRule<B> && requires(const B& b) {
  { b.linear() } -> std::same_as<linear_form>;
};

/// Decision monotone in Z: for a fixed CUT the state changes at most once as Z grows, so if
/// two Z agree every Z between them agrees (the OS/TM pre-screen relies on it). Every
/// LinearRule is one; another rule opts in with `static constexpr bool is_monotone = true`.
template <class B>
concept MonotoneRule = BoundRule<B> &&(LinearRule<B> || requires { requires B::is_monotone; });

/// PeakGrouping: cell states of a gate -> points, via `emit(double bin, std::size_t peak)`.
template <class G>
concept PeakGrouping = std::copyable<G> &&
    requires(const G& g, std::span<const cell_state> s, std::size_t first,
             std::span<const double> p, fidelity m) {
  g.group(s, first, p, m, [](double, std::size_t) {});
};

/// Refinement, declared by `static constexpr bool reads_detected_power_only = true`: `group`
/// reads `power[j]` of detected bins only, so the ranked histogram path may skip converting a
/// row whose cells it all decides early to a state other than `detected`.
template <class G>
concept DetectedPowerGrouping = PeakGrouping<G> && requires {
  requires G::reads_detected_power_only;
};

/// RangeGate: which CUT bins of a row are tested.
template <class G>
concept RangeGate = std::copyable<G> &&
    requires(const G& g, fidelity m, double res, double off, std::size_t n, std::size_t reach) {
  { g.columns(m, res, off, n, reach) } -> std::same_as<bin_span>;
};

}  // namespace radar_extract::cfar
