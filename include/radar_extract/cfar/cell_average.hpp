// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>

#include <radar_extract/cfar/detail/sum.hpp>
#include <radar_extract/cfar/reference_cells.hpp>

namespace radar_extract::cfar {

/// @brief CA: Z = mean of all reference cells, (ΣL + ΣR) / N. Same in both fidelities.
struct cell_average {
  [[nodiscard]] double estimate(const reference_cells& c) const noexcept {
    return (detail::sum(c.lag) + detail::sum(c.lead)) /
           static_cast<double>(c.lag.size() + c.lead.size());
  }
  /// Z from the half sums: (ΣL + ΣR) / divisor (a DividedSumEstimator).
  static constexpr half_sums combined = half_sums::added;
  [[nodiscard]] double divisor(std::size_t cells) const noexcept {
    return static_cast<double>(2 * cells);
  }
  [[nodiscard]] double from_sums(const window_sums& s) const noexcept {
    return (s.lag + s.lead) / divisor(s.cells);
  }
};

}  // namespace radar_extract::cfar
