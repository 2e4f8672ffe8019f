// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>

#include <radar_extract/cfar/detail/sum.hpp>
#include <radar_extract/cfar/reference_cells.hpp>
#include <radar_extract/cfar/reference_window.hpp>
#include <radar_extract/error.hpp>

namespace radar_extract::cfar {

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

  void validate(const reference_window& /*w*/, fidelity /*mode*/) const {
    if (!(k_mr > 0.0)) throw input_error("cfar::variability_index::k_mr", "must be positive");
  }
  [[nodiscard]] double from_sums(const window_sums& s) const noexcept {
    const auto w = static_cast<double>(s.cells);
    const double n = s.mode == fidelity::as_coded ? 2.0 * w : w;
    // VI > k_vi and the mean-ratio tests without divisions (all sums are positive)
    const bool var_lead = n * s.lead_sq > k_vi * (s.lead * s.lead);
    const bool var_lag = n * s.lag_sq > k_vi * (s.lag * s.lag);
    const bool different = s.lag * k_mr < s.lead || s.lag > k_mr * s.lead;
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
};

}  // namespace radar_extract::cfar
