// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>

#include <radar_extract/cfar/detail/sum.hpp>
#include <radar_extract/cfar/reference_cells.hpp>

namespace radar_extract::cfar {

/// @brief SO (CASO): Z = min(ΣL, ΣR) / (N/2). Same in both fidelities.
struct smallest_of {
  [[nodiscard]] double estimate(const reference_cells& c) const noexcept {
    return std::min(detail::sum(c.lag), detail::sum(c.lead)) / static_cast<double>(c.lag.size());
  }
  /// Z from the half sums: min(ΣL, ΣR) / divisor (a DividedSumEstimator).
  static constexpr half_sums combined = half_sums::smaller;
  [[nodiscard]] double divisor(std::size_t cells) const noexcept {
    return static_cast<double>(cells);
  }
  [[nodiscard]] double from_sums(const window_sums& s) const noexcept {
    return std::min(s.lag, s.lead) / divisor(s.cells);
  }
};

}  // namespace radar_extract::cfar
