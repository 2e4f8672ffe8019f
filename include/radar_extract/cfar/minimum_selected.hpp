// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/reference_cells.hpp>
#include <radar_extract/cfar/reference_window.hpp>
#include <radar_extract/cfar/row_context.hpp>
#include <radar_extract/error.hpp>

namespace radar_extract::cfar {

/// @brief MSCA: a sub-reference window of size m slides through each half and keeps the
/// smaller of its two edge cells; Z is the mean of those minima:
/// left = Σ_{i<w-m} min(L[i], L[i+m]), right likewise on the leading half,
/// Z = (left + right) / (2(w - m)). Same in both fidelities (the code matches the paper).
struct minimum_selected {
  std::size_t m = 8;  ///< sub-reference window size M

  /// Text parameter: `m`.
  [[nodiscard]] static parameter_table<minimum_selected> parameters() {
    return {count_parameter<minimum_selected>("m", "sub-reference window size M",
                                              &minimum_selected::m)};
  }

  void validate(const reference_window& w, fidelity /*mode*/) const {
    if (m == 0 || m >= w.cells)
      throw input_error(
          "cfar::minimum_selected::m",
          "M = " + std::to_string(m) + " must lie in [1, " + std::to_string(w.cells - 1) + "]");
  }
  [[nodiscard]] double estimate(const reference_cells& c) const noexcept {
    const std::size_t terms = c.lag.size() - m;
    double left = 0.0;
    for (std::size_t i = 0; i < terms; ++i) left += std::min(c.lag[i], c.lag[i + m]);
    double right = 0.0;
    for (std::size_t i = 0; i < terms; ++i) right += std::min(c.lead[i], c.lead[i + m]);
    return (left + right) / static_cast<double>(2 * terms);
  }
  /// Fast path: the minima once per bin (vectorised), then cancellation-free block sums of
  /// them (detail/switching_split_sums.hpp), O(1) per CUT.
  void estimate_row(const row_context& r, std::span<double> z) const;

  static constexpr bool decides_rows = true;  ///< the detector may call decide_row
  /// The row's states for a LinearRule S = T*Z (offset 0, no skipping) directly, Z not
  /// stored: a CUT at or below T*Z lowered by a rounding margin is clear; every other CUT i
  /// is decided by `decide(i, Z)` with estimate_row's Z (the detector's per-cell decision,
  /// near ties re-decided on the cells). Returns false for other rules, T < 0, negative or
  /// too large powers: the detector then takes estimate_row.
  template <class Rule, class Decide>
  bool decide_row(const row_context& r, const Rule& rule, std::span<cell_state> states,
                  Decide&& decide) const;

 private:
  /// Where a row's window sums of the minima lie: CUT i's lag window is lag_suffix[i] +
  /// lag_prefix[i], its lead window lead_suffix[i] + lead_prefix[i]; Z = (lag + lead) * scale.
  struct split_windows {
    const double* lag_suffix;
    const double* lag_prefix;
    const double* lead_suffix;
    const double* lead_prefix;
    double scale;
  };
  /// The minima and their split sums for row r (per-thread scratch, valid until the next row).
  [[nodiscard]] split_windows row_sums(const row_context& r) const;
};

}  // namespace radar_extract::cfar

#include <radar_extract/cfar/detail/minimum_selected_row.hpp>
#include <radar_extract/parameter.hpp>
