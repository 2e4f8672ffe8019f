// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/detail/level_histogram.hpp>

namespace radar_extract::cfar::detail {

/// Scratch buffers of a detector call. One per thread (thread_local), so a const detector
/// can be shared by threads; buffers grow to the longest row seen and are then reused.
struct workspace {
  static constexpr std::size_t rows = 8;  ///< azimuths processed together
  std::vector<double> power;
  std::vector<double> z;
  std::vector<cell_state> state;
  std::vector<cell_state> states;           ///< per row of a block
  std::vector<std::uint8_t> masks;          ///< per CUT, the block's detected rows (CA family)
  std::vector<std::uint8_t> skip_masks;     ///< per CUT, the block's skipped rows (BFAR)
  std::vector<double> sorted;               ///< sorted window (float OS/TM)
  std::vector<double> pre, suf;             ///< block sums of power
  std::vector<double> pre2, suf2;           ///< block sums of squares
  std::array<level_counts, rows> counts{};  ///< 8-bit window histograms, one per row

  void ensure(std::size_t bins) {
    if (state.size() < bins) {
      power.resize(rows * bins);
      z.resize(rows * bins);
      state.resize(bins);
      states.resize(rows * bins);
      masks.resize(bins);
      skip_masks.resize(bins);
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
