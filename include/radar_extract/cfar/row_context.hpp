// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include <radar_extract/cfar/fidelity.hpp>
#include <radar_extract/cfar/range_gate.hpp>
#include <radar_extract/cfar/reference_window.hpp>

namespace radar_extract::cfar {

/// @brief One azimuth as a RowEstimator sees it.
struct row_context {
  std::span<const double> power;         ///< the row in the detector domain (absolute bins)
  std::span<const std::uint8_t> levels;  ///< the raw bytes for 8-bit scans, else empty
  const std::array<double, 256>* table = nullptr;  ///< byte -> power, for 8-bit scans
  bin_span cuts;                                   ///< CUT bins; z has cuts.size() entries
  reference_window window;                         ///< the window actually used (guard resolved)
  fidelity mode = fidelity::as_coded;
};

}  // namespace radar_extract::cfar
