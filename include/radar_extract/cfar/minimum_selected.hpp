// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>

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
};

}  // namespace radar_extract::cfar

#include <radar_extract/cfar/detail/minimum_selected_row.hpp>
#include <radar_extract/parameter.hpp>
