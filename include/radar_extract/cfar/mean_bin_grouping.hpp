// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <span>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/detail/next_marked.hpp>
#include <radar_extract/cfar/fidelity.hpp>

namespace radar_extract::cfar {

/// @brief One point per contiguous run of detections, at the run's mean bin (the authors'
/// grouping, extractors-as-coded.md §1.5). `skipped` cells neither extend nor close a run.
/// In `as_coded` mode a run still open at the end of the gate is dropped, as in the code;
/// in `paper` mode it is emitted.
struct mean_bin_grouping {
  /// group() reads the power of detected bins only (OS/TM on 8-bit scans may then skip
  /// converting the rest of the row).
  static constexpr bool reads_detected_power_only = true;
  /// @param states   cell states of bins [first, first + states.size())
  /// @param power    the whole row's power (indexed by absolute bin), for the run maximum
  /// @param emit     called as `emit(double mean_bin, std::size_t strongest_bin)`
  template <class Emit>
  void group(std::span<const cell_state> states, std::size_t first, std::span<const double> power,
             fidelity mode, Emit&& emit) const {
    double sum = 0.0;
    std::size_t count = 0;
    std::size_t best = 0;
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (count == 0) {
        i = detail::next_marked(states, i);  // no run open: skip to the next detection
        if (i == states.size()) break;
      }
      const std::size_t j = first + i;
      if (states[i] == cell_state::skipped) continue;
      if (states[i] == cell_state::detected) {
        if (count == 0 || power[j] > power[best]) best = j;
        sum += static_cast<double>(j);
        ++count;
      } else if (count > 0) {
        emit(sum / static_cast<double>(count), best);
        sum = 0.0;
        count = 0;
      }
    }
    if (count > 0 && mode == fidelity::paper) emit(sum / static_cast<double>(count), best);
  }
};

}  // namespace radar_extract::cfar
