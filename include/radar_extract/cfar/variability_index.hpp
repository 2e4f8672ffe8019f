// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <span>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/detail/sum.hpp>
#include <radar_extract/cfar/linear_form.hpp>
#include <radar_extract/cfar/reference_cells.hpp>
#include <radar_extract/cfar/reference_window.hpp>
#include <radar_extract/cfar/row_context.hpp>
#include <radar_extract/error.hpp>

namespace radar_extract::cfar {

namespace detail {
struct vi_switch;
}  // namespace detail

/// @brief VI-CFAR (Smith & Varshney 2000): switches between CA, GO and SO from each half's
/// variability index VI = n Σx²/(Σx)² and the mean ratio MR = ΣL/ΣR.
/// A half is variable if VI > k_vi; the means differ if MR < 1/k_mr or MR > k_mr.
/// as_coded: n is 2w although each half has w cells (the code's VI is twice the
/// textbook one, and k_vi = 5 was tuned on that scale), and when exactly one half is
/// variable the code uses *that* half. paper: n = w and the non-variable half is used.
/// Both: neither variable -> CA (same means) or GO (different means); both variable -> SO.
struct variability_index {
  static constexpr bool needs_squares = true;  ///< from_sums reads lag_sq and lead_sq
  double k_vi = 5.0;                           ///< variability threshold V
  double k_mr = 1.5;                           ///< mean-ratio threshold R

  /// Text parameters: `k_vi`, `k_mr`.
  [[nodiscard]] static parameter_table<variability_index> parameters() {
    using E = variability_index;
    return {real_parameter<E>("k_vi", "variability threshold V (K_VI)", &E::k_vi),
            real_parameter<E>("k_mr", "mean-ratio threshold R (K_MR)", &E::k_mr)};
  }

  void validate(const reference_window& /*w*/, fidelity /*mode*/) const {
    if (!(k_mr > 0.0)) throw input_error("cfar::variability_index::k_mr", "must be positive");
  }
  /// Z from the half sums, with the tests written as the references write them (divisions
  /// included), so that a tie is decided the same way.
  [[nodiscard]] double from_sums(const window_sums& s) const noexcept {
    const auto w = static_cast<double>(s.cells);
    bool var_lead = false;
    bool var_lag = false;
    bool different = false;
    if (s.mode == fidelity::as_coded) {  // the authors' expressions
      var_lead = 2.0 * w * s.lead_sq / (s.lead * s.lead) > k_vi;
      var_lag = 2.0 * w * s.lag_sq / (s.lag * s.lag) > k_vi;
      const double mr = s.lag / s.lead;
      different = mr < 1.0 / k_mr || mr > k_mr;
    } else {  // the textbook reference's: VI = n Σx²/(Σx)², MR of the means
      var_lead = w * s.lead_sq / (s.lead * s.lead) > k_vi;
      var_lag = w * s.lag_sq / (s.lag * s.lag) > k_vi;
      const double mr = (s.lag / w) / (s.lead / w);
      different = mr < 1.0 / k_mr || mr > k_mr;
    }
    if (!var_lead && !var_lag) {
      return different ? std::max(s.lag, s.lead) / w : (s.lag + s.lead) / (2.0 * w);
    }
    if (var_lead && var_lag) return std::min(s.lag, s.lead) / w;
    const bool use_lead = s.mode == fidelity::as_coded ? var_lead : var_lag;
    return (use_lead ? s.lead : s.lag) / w;
  }
  [[nodiscard]] double estimate(const reference_cells& c) const noexcept {
    return from_sums({detail::sum(c.lag), detail::sum(c.lead), detail::sum_sq(c.lag),
                      detail::sum_sq(c.lead), c.lag.size(), c.cut, c.mode});
  }
  /// Fast path: window sums and sums of squares from cancellation-free block sums kept as
  /// (sum, square) pairs, the tests without divisions; a test within 1e-12 (relative) of
  /// its tie is re-decided by `estimate` on the cells, in the references' order.
  void estimate_row(const row_context& r, std::span<double> z) const;
  /// The same for the detector deciding with `rule`: VI's Z is never below the smaller half
  /// mean, so for a LinearRule S = T*Z (+ b) with T >= 0 a CUT at or below S of that mean (lowered
  /// by a rounding margin) is not detected whatever the switch decides; such a CUT gets that
  /// lower bound as z (its decision is the exact one) and skips the sums of squares and the
  /// switch. Every other CUT gets Z as above; other rules, T < 0 or negative powers: as above.
  template <class Rule>
  void estimate_row(const row_context& r, std::span<double> z, const Rule& rule) const;

  static constexpr bool decides_rows = true;  ///< the detector may call decide_row
  /// The row's states for a LinearRule S = T*Z (offset 0, no skipping) directly: the CUTs the
  /// bound settles are clear, every other CUT i is decided by `decide(i, Z)` (the detector's
  /// per-cell decision, near ties re-decided on the cells). Returns false (nothing written
  /// that counts) for other rules, T < 0 or negative powers: the detector then takes
  /// estimate_row.
  template <class Rule, class Decide>
  bool decide_row(const row_context& r, const Rule& rule, std::span<cell_state> states,
                  Decide&& decide) const;

 private:
  /// `estimate` on the cells of CUT j of the row (the exact fallback of the fast paths).
  [[nodiscard]] double estimate_at(const row_context& r, std::size_t j) const;
  /// The screen and the exact path for the CUTs it leaves: each gets `out(i, Z)`; with
  /// StoreBound the screened CUTs get the bound in z. False if the screen does not apply.
  template <bool StoreBound, class Rule, class Out>
  bool screen_row(const row_context& r, const Rule& rule, std::span<double> z, Out&& out) const;
  /// On 8-bit rows, for S = T*Z (T >= 0), before the sums: a CUT at or below T v[m] / w, m the
  /// smaller of its halves' largest bytes, is clear (Z is never below that); the others take
  /// direct window sums, the sum screen and the switch, each decided by `decide(i, Z)`. False
  /// if the bytes cannot be screened (float rows, a table not non-decreasing non-negative).
  template <class Decide>
  bool byte_screen_row(const row_context& r, const linear_form& f, Decide&& decide) const;
  /// Z of CUT j from its window sums (sums of squares from `squares(a)` for the window at
  /// a): the switch with its near-tie checks, `estimate` on the cells for a near tie or a sum
  /// not > 0 or not finite.
  template <class Squares>
  [[nodiscard]] double switched_z(const row_context& r, const detail::vi_switch& sw, std::size_t j,
                                  double sl, double sr, Squares&& squares) const;
};

}  // namespace radar_extract::cfar

#include <radar_extract/cfar/detail/vi_row.hpp>
#include <radar_extract/parameter.hpp>
