// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <vector>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/detail/level_histogram.hpp>

namespace radar_extract::cfar::detail {

/// Scratch buffers of a detector call. One per thread (thread_local), so a const detector
/// can be shared by threads; buffers grow to the longest row seen and are then reused.
struct workspace {
  std::vector<double> power;
  std::vector<double> z;
  std::vector<cell_state> state;
  std::vector<double> sorted;
  std::vector<double> aux;         ///< per-bin derived values (squares, minima)
  std::vector<double> pre, suf;    ///< block sums of power
  std::vector<double> pre2, suf2;  ///< block sums of aux
  level_histogram hist;

  void ensure(std::size_t bins) {
    if (power.size() < bins) {
      power.resize(bins);
      z.resize(bins);
      state.resize(bins);
      aux.resize(bins);
      pre.resize(bins);
      suf.resize(bins);
      pre2.resize(bins);
      suf2.resize(bins);
    }
  }
};

[[nodiscard]] inline workspace& thread_workspace() {
  thread_local workspace ws;
  return ws;
}

}  // namespace radar_extract::cfar::detail
