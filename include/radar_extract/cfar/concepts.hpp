// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <span>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/fidelity.hpp>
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
/// form is always correct; the refinements below unlock fast paths (chosen with if constexpr).
/// Optional members: `validate(const reference_window&, fidelity)` (throws input_error) and
/// `guard(const reference_window&, fidelity) -> std::size_t` (the guard actually used).
template <class E>
concept ClutterEstimator = std::copyable<E> && requires(const E& e, const reference_cells& c) {
  { e.estimate(c) } -> std::convertible_to<double>;
};

/// Refinement: Z from the two half-window sums (and sums of squares when
/// `E::needs_squares`), which the detector keeps as O(1) running sums.
template <class E>
concept RunningSumEstimator = ClutterEstimator<E> && requires(const E& e, const window_sums& s) {
  { e.from_sums(s) } -> std::convertible_to<double>;
};

/// Refinement: Z is the mean of the ascending-sorted reference cells with ranks in
/// `ranks(N, mode)` (OS: one rank; TM: the trimmed middle). 8-bit scans use an exact sliding
/// 256-level histogram, float scans a sorted sliding window.
template <class E>
concept RankedEstimator = ClutterEstimator<E> && requires(const E& e, std::size_t n, fidelity m) {
  { e.ranks(n, m) } -> std::same_as<rank_range>;
};

/// Refinement: the estimator fills Z for every CUT of a row itself (its own fast path).
/// Two optional hooks let it use the detector's bound threshold rule (`rule` below, the
/// result of `Threshold::bind`); an estimator without them is unaffected (VI has both):
/// - `estimate_row(r, z, rule)`, called instead of `estimate_row(r, z)`: a CUT whose decision
///   the estimator already knows may get any z that `rule` decides the same way (VI: a lower
///   bound of Z for CUTs that cannot be detected); the detector then decides every CUT from z
///   as usual, near ties re-decided on the cells.
/// - `static constexpr bool decides_rows = true` and
///   `bool decide_row(r, rule, std::span<cell_state> states, decide)`, tried first: it writes
///   every CUT's state itself, calling `decide(i, Z)` (the detector's per-cell decision with
///   the near-tie re-check) for each CUT i it does not settle; returning false declines the
///   row (for this rule or these values), which then takes `estimate_row` and the decide loop.
/// Both must give exactly the states the plain per-cell definition gives.
template <class E>
concept RowEstimator = ClutterEstimator<E> &&
    requires(const E& e, const row_context& r, std::span<double> z) {
  e.estimate_row(r, z);
};

/// DetectorLaw: byte-scale sample -> detector power, plus a 256-entry table for 8-bit scans.
/// `L::is_monotone` (non-decreasing) permits the histogram fast paths.
template <class L>
concept DetectorLaw = std::copyable<L> && requires(const L& l, double b) {
  { l.power(b) } -> std::convertible_to<double>;
  { L::table() } -> std::convertible_to<const std::array<double, 256>&>;
};

/// ThresholdRule: bound once per scan to the law and fidelity, then decides each cell from
/// its power and Z (`S = T*Z`, `S = T*Z + b`, ...).
template <class R, class Law>
concept ThresholdRule = std::copyable<R> && requires(const R& r, const Law& law, fidelity m) {
  { r.bind(law, m).decide(1.0, 1.0) } -> std::same_as<cell_state>;
};

/// PeakGrouping: cell states of a gate -> points, via `emit(double bin, std::size_t peak)`.
/// Optional: `static constexpr bool reads_detected_power_only = true` when `group` reads
/// `power[j]` of detected bins only; OS/TM on 8-bit scans then convert only those bins.
template <class G>
concept PeakGrouping = std::copyable<G> &&
    requires(const G& g, std::span<const cell_state> s, std::size_t first,
             std::span<const double> p, fidelity m) {
  g.group(s, first, p, m, [](double, std::size_t) {});
};

/// RangeGate: which CUT bins of a row are tested.
template <class G>
concept RangeGate = std::copyable<G> &&
    requires(const G& g, fidelity m, double res, double off, std::size_t n, std::size_t reach) {
  { g.columns(m, res, off, n, reach) } -> std::same_as<bin_span>;
};

}  // namespace radar_extract::cfar
