// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>

namespace radar_extract::cfar::detail {

/// power[j] = table[in[j]] for j in [lo, hi): a detector law's 256-entry byte table applied
/// to one row of 8-bit samples. Four independent loads per step, so the table reads of one
/// step do not wait on each other.
inline void byte_power(const double* table, const std::uint8_t* in, std::size_t lo, std::size_t hi,
                       double* power) noexcept {
  std::size_t j = lo;
  for (; j + 4 <= hi; j += 4) {
    const double p0 = table[in[j]];
    const double p1 = table[in[j + 1]];
    const double p2 = table[in[j + 2]];
    const double p3 = table[in[j + 3]];
    power[j] = p0;
    power[j + 1] = p1;
    power[j + 2] = p2;
    power[j + 3] = p3;
  }
  for (; j < hi; ++j) power[j] = table[in[j]];
}

}  // namespace radar_extract::cfar::detail
