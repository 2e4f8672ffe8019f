// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <span>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/fidelity.hpp>

namespace radar_extract::cfar {

/// @brief One point per contiguous run of detections, at its strongest bin (first on ties).
/// Runs are delimited as in mean_bin_grouping (same `skipped` and open-run rules).
struct run_max_grouping {
  /// group() reads the power of detected bins only (OS/TM on 8-bit scans may then skip
  /// converting the rest of the row).
  static constexpr bool reads_detected_power_only = true;
  /// Same contract as mean_bin_grouping::group; `emit(double bin, std::size_t bin)`.
  template <class Emit>
  void group(std::span<const cell_state> states, std::size_t first, std::span<const double> power,
             fidelity mode, Emit&& emit) const {
    std::size_t count = 0;
    std::size_t best = 0;
    for (std::size_t i = 0; i < states.size(); ++i) {
      const std::size_t j = first + i;
      if (states[i] == cell_state::skipped) continue;
      if (states[i] == cell_state::detected) {
        if (count == 0 || power[j] > power[best]) best = j;
        ++count;
      } else if (count > 0) {
        emit(static_cast<double>(best), best);
        count = 0;
      }
    }
    if (count > 0 && mode == fidelity::paper) emit(static_cast<double>(best), best);
  }
};

}  // namespace radar_extract::cfar
