// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <span>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/fidelity.hpp>

namespace radar_extract::cfar {

/// @brief No grouping: every detected bin is a point.
struct every_bin_grouping {
  /// group() reads the power of detected bins only (OS/TM on 8-bit scans may then skip
  /// converting the rest of the row).
  static constexpr bool reads_detected_power_only = true;
  /// Same contract as mean_bin_grouping::group; `emit(double bin, std::size_t bin)`.
  template <class Emit>
  void group(std::span<const cell_state> states, std::size_t first,
             std::span<const double> /*power*/, fidelity /*mode*/, Emit&& emit) const {
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (states[i] == cell_state::detected) emit(static_cast<double>(first + i), first + i);
    }
  }
};

}  // namespace radar_extract::cfar
