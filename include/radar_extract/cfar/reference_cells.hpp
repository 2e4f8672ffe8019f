// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <radar_extract/cfar/fidelity.hpp>

namespace radar_extract::cfar {

/// @brief What a clutter estimator sees for one CUT: the lagging (lower-range) and leading
/// (higher-range) reference cells in the detector's power domain, and the CUT itself.
struct reference_cells {
  std::span<const double> lag;   ///< lagging half, ascending bin order
  std::span<const double> lead;  ///< leading half, ascending bin order
  double cut = 0.0;              ///< the CUT's power
  fidelity mode = fidelity::as_coded;
};

/// @brief Window sums for running-sum estimators (kept by the detector, O(1) per cell).
struct window_sums {
  double lag = 0.0;       ///< sum of the lagging half
  double lead = 0.0;      ///< sum of the leading half
  double lag_sq = 0.0;    ///< sum of squares of the lagging half (if the estimator asks)
  double lead_sq = 0.0;   ///< sum of squares of the leading half (if the estimator asks)
  std::size_t cells = 0;  ///< cells per half
  double cut = 0.0;       ///< the CUT's power
  fidelity mode = fidelity::as_coded;
};

/// @brief How a DividedSumEstimator combines the two half sums before its division
/// (cfar/concepts.hpp): ΣL + ΣR (CA), max(ΣL, ΣR) (GO), min(ΣL, ΣR) (SO).
enum class half_sums : std::uint8_t { added, greater, smaller };

/// @brief Half-open rank range [first, last) of the ascending-sorted reference cells whose
/// mean is the clutter estimate (an order statistic is a range of one).
struct rank_range {
  std::size_t first = 0;
  std::size_t last = 0;
};

}  // namespace radar_extract::cfar
