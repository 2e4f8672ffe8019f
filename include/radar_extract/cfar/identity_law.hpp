// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>

namespace radar_extract::cfar {

/// @brief Samples already are power (e.g. float scans from a simulator or Monte Carlo).
struct identity_law {
  static constexpr bool is_monotone = true;  ///< allows the 8-bit histogram fast paths
  [[nodiscard]] static double power(double b) noexcept { return b; }
  [[nodiscard]] static const std::array<double, 256>& table() {
    static const std::array<double, 256> t = [] {
      std::array<double, 256> v{};
      for (int i = 0; i < 256; ++i) v[static_cast<unsigned>(i)] = i;
      return v;
    }();
    return t;
  }
};

}  // namespace radar_extract::cfar
