// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>

#include <radar_extract/cfar/range_gate.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/extractors/fidelity.hpp>

namespace radar_extract::extractors::detail {

/// The bins [first, last) an un-windowed extractor (K-strongest, CFEAR, Cen 2018) tests:
/// as coded `[int(minr/res), maxr/res)` ignoring the offset; in the paper reading the bins
/// whose range `j*res + offset` lies in [min, max].
[[nodiscard]] inline cfar::bin_span plain_columns(fidelity mode, double min_range_m,
                                                  double max_range_m, double resolution,
                                                  double range_offset, std::size_t bins) {
  return mode == fidelity::as_coded
             ? cfar::as_coded_columns(min_range_m, max_range_m, resolution, bins, 0.0, 0.0)
             : cfar::range_columns(min_range_m, max_range_m, resolution, range_offset, bins);
}

/// Throws input_error naming `name` unless min <= max and both are finite and >= 0.
inline void check_range_limits(const char* who, double min_range_m, double max_range_m) {
  if (!(min_range_m >= 0.0) || !(max_range_m >= min_range_m) ||
      !(max_range_m < 1e9))  // also rejects NaN and inf
    throw input_error(std::string(who) + ".min_range/max_range",
                      "need 0 <= min_range <= max_range (finite metres)");
}

}  // namespace radar_extract::extractors::detail
