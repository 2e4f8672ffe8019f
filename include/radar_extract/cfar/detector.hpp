// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include <radar_extract/cfar/concepts.hpp>
#include <radar_extract/cfar/detail/byte_power.hpp>
#include <radar_extract/cfar/detail/workspace.hpp>
#include <radar_extract/cfar/detector_law.hpp>
#include <radar_extract/cfar/fidelity_parameter.hpp>
#include <radar_extract/cfar/mean_bin_grouping.hpp>
#include <radar_extract/cfar/range_gate.hpp>
#include <radar_extract/cfar/reference_window.hpp>
#include <radar_extract/cfar/scaled_threshold.hpp>
#include <radar_extract/cfar/strategy/choose.hpp>
#include <radar_extract/cfar/strategy/scan_job.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/parameter.hpp>
#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::cfar {

/// @brief A CFAR detector composed of policies; an aggregate, so configure it with
/// designated initialisers, e.g.
/// `cfar::os_cfar{.estimator = {.k = 50}, .threshold = {.scale = 120}}`.
///
/// The definition, per azimuth: samples -> power (Law), Z per CUT from its reference cells
/// (Estimator), cell state from power and Z (Threshold), points (Grouping) for the CUT bins
/// chosen by the Gate. Each point has its azimuth's timestamp and encoder angle, range
/// `bin * resolution + offset`, and intensity = the sample at the strongest bin of its run.
/// `mode` selects the paper or the as-coded definition of every policy (see docs/cfar.md).
///
/// How Z and the states are computed is a strategy chosen from the policies' hooks
/// (cfar/concepts.hpp) by strategy::choose, whose overloads are the priority list (row
/// estimator, block sums, running sums, ranked histogram, sorted window, per cell); each
/// strategy gives the states of the definition.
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

  /// Text parameters, each declared next to its policy's fields (DeclaresParameters): the
  /// threshold rule's, the window's, the gate's, `fidelity`, then the estimator's.
  [[nodiscard]] static parameter_table<detector> parameters() {
    parameter_table<detector> table;
    append_declared_parameters(table, &detector::threshold);
    append_declared_parameters(table, &detector::window);
    append_declared_parameters(table, &detector::gate);
    table.push_back(fidelity_parameter(&detector::mode));
    append_declared_parameters(table, &detector::estimator);
    return table;
  }

  /// As coded, OS (AuthorsFloatTies) with the authors' rule and law decides the cells near
  /// the threshold with the authors' float numerics (strategy/scan_job.hpp).
  static constexpr bool authors_ties = AuthorsFloatTies<Estimator> &&
                                       std::same_as<Threshold, scaled_threshold> &&
                                       std::same_as<Law, square_law>;
  /// What every strategy sees of one scan of `Sample`.
  template <class Sample>
  using job_for =
      strategy::scan_job<Estimator, bound_rule_t<Threshold, Law>, Law, Sample, authors_ties>;
  /// The strategy that decides scans of `Sample` (the priority list of docs/cfar.md).
  template <class Sample>
  using strategy_for = strategy::chosen_t<Grouping, job_for<Sample>>;

  /// The window the estimator actually uses (as coded, OS and TM drop the guard cells).
  [[nodiscard]] reference_window effective_window() const noexcept {
    reference_window w{window.guard, window.cells};
    if constexpr (ChoosesGuard<Estimator>) w.guard = estimator.guard(w, mode);
    return w;
  }

  /// Throws input_error naming the first bad parameter.
  void check() const {
    const reference_window w = effective_window();
    if (w.cells == 0)
      throw input_error("cfar::detector::window.cells", "needs at least one reference cell");
    if constexpr (ValidatesWindow<Estimator>) estimator.validate(w, mode);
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
    const job_for<Sample> job{estimator, rule, scan, w, cuts, mode, ws};
    const auto decider = strategy::choose<Grouping>(job, strategy::top_priority{});
    // Rows in blocks: power of the block's rows, then their states, then their points.
    constexpr std::size_t block = detail::workspace::rows;
    for (std::size_t a0 = 0; a0 < scan.azimuth_count; a0 += block) {
      const std::size_t nb = std::min(block, scan.azimuth_count - a0);
      if (decider.reads_power())
        for (std::size_t r = 0; r < nb; ++r)
          to_power(scan.row(a0 + r), cuts, w, ws.power.data() + r * scan.bin_count);
      decider.decide(a0, nb, [&](std::size_t a, std::size_t r, std::span<const cell_state> st) {
        const std::span<const double> power(ws.power.data() + r * scan.bin_count, scan.bin_count);
        const std::span<const Sample> row = scan.row(a);
        const azimuth_points at_azimuth(scan.azimuths_rad[a], scan.timestamps_us[a],
                                        static_cast<std::uint32_t>(a));
        grouping.group(st, cuts.first, power, mode, [&](double bin, std::size_t peak) {
          out.push_back(at_azimuth.at(scan.range_of_bin(bin), static_cast<float>(row[peak])));
        });
      });
    }
  }

 private:
  /// Power of the bins the CUTs' windows reach, [cuts.first-1-reach, cuts.last+reach).
  template <class Sample>
  void to_power(std::span<const Sample> row, bin_span cuts, const reference_window& w,
                double* power) const {
    const std::size_t lo = cuts.first - 1 - w.reach();
    const std::size_t hi = cuts.last + w.reach();
    if constexpr (std::is_same_v<Sample, std::uint8_t>) {
      detail::byte_power(Law::table().data(), row.data(), lo, hi, power);
    } else {
      for (std::size_t j = lo; j < hi; ++j) power[j] = law.power(static_cast<double>(row[j]));
    }
  }
};

}  // namespace radar_extract::cfar
