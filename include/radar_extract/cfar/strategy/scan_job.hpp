// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/concepts.hpp>
#include <radar_extract/cfar/detail/authors_power.hpp>
#include <radar_extract/cfar/detail/decide_linear.hpp>
#include <radar_extract/cfar/detail/workspace.hpp>
#include <radar_extract/cfar/linear_form.hpp>
#include <radar_extract/cfar/range_gate.hpp>
#include <radar_extract/cfar/reference_cells.hpp>
#include <radar_extract/cfar/reference_window.hpp>
#include <radar_extract/cfar/row_context.hpp>
#include <radar_extract/polar_scan.hpp>

/// The strategies of `cfar::detector` (docs/cfar.md, "Which code runs"): each decides the
/// CUTs of a block of rows as the per-cell definition does, faster for the policies whose
/// hooks it needs; choose.hpp picks one per policy set.
namespace radar_extract::cfar::strategy {

/// @brief One scan's detection as every strategy sees it: the policies (estimator, bound
/// rule, law), the window actually used, the CUT bins, the scan and its scratch buffers,
/// and the per-cell decision that each strategy's Z feeds.
///
/// `AuthorsTies`: the as-coded OS configuration of the authors (AuthorsFloatTies with
/// `scaled_threshold` on `square_law`), whose cells near the threshold are decided with the
/// authors' float numerics.
template <class Estimator, class Rule, class Law, class Sample, bool AuthorsTies>
struct scan_job {
  using estimator_type = Estimator;
  using rule_type = Rule;
  using law_type = Law;
  using sample_type = Sample;
  static constexpr bool authors_tie_policy = AuthorsTies;
  /// Relative distance |CUT - S| below which a fast path's Z is not trusted (decide_checked).
  static constexpr double near_tie = 1e-10;

  const Estimator& estimator;
  const Rule& rule;
  const polar_scan_view<Sample>& scan;
  reference_window window;  ///< guard resolved (detector::effective_window)
  bin_span cuts;
  fidelity mode;
  detail::workspace& ws;

  [[nodiscard]] std::size_t bins() const noexcept { return scan.bin_count; }
  /// Power of row r of the block (absolute bins; converted in [cuts.first-1-reach, last+reach)).
  [[nodiscard]] double* power(std::size_t r) const noexcept { return ws.power.data() + r * bins(); }
  /// Z of row r of the block, one per CUT.
  [[nodiscard]] std::span<double> z(std::size_t r) const noexcept {
    return {ws.z.data() + r * bins(), cuts.size()};
  }
  /// States of row r of a block decided together (the fused strategies).
  [[nodiscard]] std::span<cell_state> block_states(std::size_t r) const noexcept {
    return {ws.states.data() + r * bins(), cuts.size()};
  }
  /// States of the row being decided (the strategies that decide one row at a time).
  [[nodiscard]] std::span<cell_state> row_states() const noexcept {
    return {ws.state.data(), cuts.size()};
  }
  /// The row estimator's view of row r of the block (scan azimuth a).
  [[nodiscard]] row_context context(std::size_t a, std::size_t r) const noexcept {
    row_context ctx{{power(r), bins()}, {}, nullptr, cuts, window, mode};
    if constexpr (std::is_same_v<Sample, std::uint8_t>) {
      ctx.levels = scan.row(a);
      ctx.table = &Law::table();
    }
    return ctx;
  }

  [[nodiscard]] bool authors_ties() const noexcept {
    return authors_tie_policy && mode == fidelity::as_coded;
  }

  /// The threshold S for clutter z: the rule's `level`, else its linear form.
  [[nodiscard]] double level(double z) const noexcept {
    if constexpr (LevelRule<Rule>) {
      return rule.level(z);
    } else {
      const linear_form f = rule.linear();
      return f.scale * z + f.offset;
    }
  }

  /// Decides CUT j from a Z computed by a fast path whose rounding differs from the plain
  /// per-cell computation: when S is within near_tie (relative) of the CUT, the tie is
  /// settled with `estimator.estimate` on the actual cells, in the plain evaluation order
  /// (exact ties are common with 8-bit data, e.g. T = 100 is exactly 20 byte steps). A rule
  /// with neither `level` nor `linear` cannot be checked and decides from z.
  [[nodiscard]] cell_state decide_checked(const double* p, std::size_t j, double z) const {
    const double cut = p[j];
    if constexpr (LevelRule<Rule> || LinearRule<Rule>) {
      const double s = level(z);
      if (std::abs(cut - s) <= near_tie * std::max(std::abs(cut), std::abs(s))) {
        const std::size_t g = window.guard;
        const std::size_t n = window.cells;
        const reference_cells c{std::span<const double>(p + (j - g - n), n),
                                std::span<const double>(p + (j + g + 1), n), cut, mode};
        return rule.decide(cut, static_cast<double>(estimator.estimate(c)));
      }
    }
    return rule.decide(cut, z);
  }

  /// Decides the CUTs of one row from their Z (`decide_checked` per cell); a LinearRule takes
  /// a vectorised loop with the same decisions (detail/decide_linear.hpp).
  void decide_cuts(std::span<const Sample> row, const double* p, std::span<const double> z,
                   std::span<cell_state> st) const {
    const bool authors = authors_ties();
    const auto per_cell = [&](std::size_t i) {
      const std::size_t j = cuts.first + i;
      if constexpr (authors_tie_policy) {
        if (authors && near_authors_tie(p[j], z[i])) {
          st[i] = authors_decision_on_cells(row, p, j, z[i]);
          return;
        }
      }
      st[i] = decide_checked(p, j, z[i]);
    };
    if constexpr (LinearRule<Rule>) {
      const linear_form f = rule.linear();
      // (as coded OS: the authors' band is wider than near_tie; its cells go to per_cell)
      const double tol = authors ? detail::authors_tie_band : near_tie;
      if (f.offset == 0.0 && !f.skip_below_offset) {
        detail::decide_linear<false>(f, p + cuts.first, z.data(), cuts.size(), tol, st.data(),
                                     per_cell);
      } else {
        detail::decide_linear<true>(f, p + cuts.first, z.data(), cuts.size(), tol, st.data(),
                                    per_cell);
      }
    } else {
      for (std::size_t i = 0; i < cuts.size(); ++i) per_cell(i);
    }
  }

  /// True when the authors' float test may decide this cell otherwise than the exact one.
  [[nodiscard]] bool near_authors_tie(double cut, double z) const noexcept {
    const double s = rule.level(z);
    return std::abs(cut - s) <= detail::authors_tie_band * std::max(std::abs(cut), std::abs(s));
  }

  /// The authors' decision from the samples of the CUT and of the cell holding Z.
  [[nodiscard]] cell_state authors_decision(float cut_sample, float z_sample) const noexcept {
    return detail::authors_exceeds_scaled(detail::authors_square_law_power(cut_sample),
                                          detail::authors_square_law_power(z_sample), rule.scale)
               ? cell_state::detected
               : cell_state::clear;
  }

  /// The authors' decision of CUT j whose exact Z (an order statistic) is the power of one of
  /// its reference cells: that cell's sample gives the authors' Z.
  [[nodiscard]] cell_state authors_decision_on_cells(std::span<const Sample> row, const double* p,
                                                     std::size_t j, double z) const {
    const std::size_t g = window.guard;
    const std::size_t n = window.cells;
    const auto cut_sample = static_cast<float>(row[j]);
    for (std::size_t i = j - g - n; i <= j + g + n; ++i)
      if ((i < j - g || i > j + g) && p[i] == z)
        return authors_decision(cut_sample, static_cast<float>(row[i]));
    return decide_checked(p, j, z);  // (Z is always a cell's power)
  }
};

}  // namespace radar_extract::cfar::strategy
