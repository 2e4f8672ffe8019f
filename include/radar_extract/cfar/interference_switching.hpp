// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/detail/sum.hpp>
#include <radar_extract/cfar/reference_cells.hpp>
#include <radar_extract/cfar/reference_window.hpp>
#include <radar_extract/cfar/row_context.hpp>
#include <radar_extract/error.hpp>

namespace radar_extract::cfar {

/// @brief IS-CFAR: reference cells are split by `x < alpha * CUT`.
/// as_coded (extractors-as-coded.md §2.7, precedence bugs kept): with n_a/n_b the counts of
/// cells below alpha*CUT on the lagging/leading side and L0/R0 their sums,
///   n_a<=n_ti && n_b<=n_ti: Z = ΣL + ΣR/(2w);   n_a>n_ti && n_b>n_ti: Z = L0 + R0/(n_a+n_b);
///   n_a<=n_ti && n_b>n_ti:  Z = ΣL/w;           otherwise:           Z = ΣR/w.
/// paper (Section III): cells above alpha*CUT are interferers; if both halves hold at most
/// `interferers` of them, Z = mean of the non-interfering cells; if exactly one half exceeds
/// it, Z = mean of that half; if both do, Z = mean of all cells.
/// The paper's I relates to the code's N_TI by N_TI = w - I - 1 (I = 6 is N_TI = 43): the
/// two switch alike, and differ in the two estimates the code forms with C++ precedence.
/// `literal` (paper fidelity) chooses between the text's means (true, the type's default)
/// and the code's half-window sums in those two cases (false): Z = L0 + R0/(n_a+n_b) with the
/// non-interfering cells, Z = ΣL + ΣR/(2w) with all, ~w times the means. Table I's beta_I and
/// alpha_I were tuned on the code, so only the sums reproduce the paper's results with them:
/// `cfar::presets::is` sets literal = false (docs/extractors.md, "IS-CFAR in the paper fidelity").
struct interference_switching {
  double alpha = 0.075;         ///< alpha_I
  std::size_t n_ti = 43;        ///< as_coded: bound on the count of cells below alpha*CUT
  std::size_t interferers = 6;  ///< paper: I, bound on the count of interferers per half
  bool literal = true;          ///< paper: the text's means (true) or the code's sums (false)

  /// Text parameters: `alpha`, `n_ti`, `interferers`, `literal`.
  [[nodiscard]] static parameter_table<interference_switching> parameters() {
    using E = interference_switching;
    return {real_parameter<E>("alpha", "alpha_I: cells below alpha*CUT are clutter", &E::alpha),
            count_parameter<E>("n_ti", "as coded: bound on clutter cells (N_TI)", &E::n_ti),
            count_parameter<E>("interferers", "paper: bound I on interferers per half",
                               &E::interferers),
            flag_parameter<E>("literal",
                              "paper: true = the text's means word for word, false = the "
                              "code's half-window sums (Table I's scale)",
                              &E::literal)};
  }

  void validate(const reference_window& w, fidelity /*mode*/) const {
    if (!(alpha > 0.0))
      throw input_error("cfar::interference_switching::alpha", "must be positive");
    if (interferers >= w.cells)
      throw input_error("cfar::interference_switching::interferers",
                        "I = " + std::to_string(interferers) + " must be below the half " +
                            "window of " + std::to_string(w.cells));
  }

  [[nodiscard]] double estimate(const reference_cells& c) const noexcept {
    const double thr = alpha * c.cut;
    const auto w = static_cast<double>(c.lag.size());
    if (c.mode == fidelity::as_coded) {
      std::size_t na = 0;
      std::size_t nb = 0;
      double l0 = 0.0;
      double r0 = 0.0;
      double sl = 0.0;
      double sr = 0.0;
      for (const double x : c.lag) {
        sl += x;
        if (x < thr) {
          ++na;
          l0 += x;
        }
      }
      for (const double x : c.lead) {
        sr += x;
        if (x < thr) {
          ++nb;
          r0 += x;
        }
      }
      if (na <= n_ti && nb <= n_ti) return sl + sr / (2.0 * w);
      if (na > n_ti && nb > n_ti) return l0 + r0 / static_cast<double>(na + nb);
      if (na <= n_ti && nb > n_ti) return sl / w;
      return sr / w;
    }
    std::size_t ia = 0;
    std::size_t ib = 0;
    double clean_lag = 0.0;
    double clean_lead = 0.0;
    for (const double x : c.lag) {
      if (x > thr)
        ++ia;
      else
        clean_lag += x;
    }
    for (const double x : c.lead) {
      if (x > thr)
        ++ib;
      else
        clean_lead += x;
    }
    const auto n_clean = static_cast<double>(c.lag.size() + c.lead.size() - ia - ib);
    if (ia <= interferers && ib <= interferers)
      return literal ? (clean_lag + clean_lead) / n_clean : clean_lag + clean_lead / n_clean;
    if (ia > interferers && ib > interferers)
      return literal ? (detail::sum(c.lag) + detail::sum(c.lead)) / (2.0 * w)
                     : detail::sum(c.lag) + detail::sum(c.lead) / (2.0 * w);
    return (ia > interferers ? detail::sum(c.lag) : detail::sum(c.lead)) / w;
  }

  /// Fast path for 8-bit rows (both fidelities): every CUT first gets the level of the
  /// common case (neither half switched) from cancellation-free block sums; a byte-domain
  /// pre-screen (a lower bound of each half's k-th largest byte against the CUT's
  /// "below alpha*CUT" byte level, detail/is_comb_bound.hpp) proves that case for almost
  /// every CUT, and only the rest count their cells exactly. Float scans use `estimate` per
  /// cell.
  void estimate_row(const row_context& r, std::span<double> z) const;

  static constexpr bool decides_rows = true;  ///< the detector may call decide_row
  /// The row's states for a LinearRule S = T*Z (offset 0, no skipping, T >= 0) on 8-bit
  /// rows directly: a CUT at or below T times a power its Z cannot be below (from the
  /// largest byte of a half proven common, detail/is_screen.hpp) is clear without any sum;
  /// every other CUT i gets its Z from exact counts and direct window sums and is decided by
  /// `decide(i, Z)` (the detector's per-cell decision, near ties re-decided on the cells).
  /// Returns false (nothing written that counts) otherwise: the detector takes estimate_row.
  template <class Rule, class Decide>
  bool decide_row(const row_context& r, const Rule& rule, std::span<cell_state> states,
                  Decide&& decide) const;

 private:
  /// k: a half is in the common case when at least k of its cells reach the CUT's level.
  [[nodiscard]] std::size_t common_count(const row_context& r) const noexcept;
  /// Z of CUT j (8-bit row, 0 < k <= w) whose halves the bound may not have proven common:
  /// exact counts of the unproven halves, then the case's estimate from the window sums it
  /// needs, `half_sum(a)` for the window starting at bin a (or the cells below / clean cells
  /// when both halves switch).
  template <class HalfSum>
  [[nodiscard]] double switched_z(const row_context& r, std::size_t j, std::size_t level,
                                  bool lag_common, bool lead_common, HalfSum&& half_sum) const;
};

}  // namespace radar_extract::cfar

#include <radar_extract/cfar/detail/interference_switching_row.hpp>
#include <radar_extract/parameter.hpp>
