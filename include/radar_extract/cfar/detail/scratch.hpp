// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <vector>

namespace radar_extract::cfar::detail {

/// A per-thread buffer for the generic (per-cell) estimator paths; grows, never shrinks.
[[nodiscard]] inline std::vector<double>& generic_scratch() {
  thread_local std::vector<double> buffer;
  return buffer;
}

}  // namespace radar_extract::cfar::detail
