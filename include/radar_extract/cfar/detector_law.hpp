// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cmath>

#include <radar_extract/units.hpp>

namespace radar_extract::cfar {

/// @brief Square-law detector on linear power, `10^(b/10)` for a byte-scale sample b
/// (what the paper and the authors' code threshold).
struct square_law {
  static constexpr bool is_monotone = true;  ///< allows the 8-bit histogram fast paths
  [[nodiscard]] static double power(double b) noexcept { return std::pow(10.0, b / 10.0); }
  [[nodiscard]] static const std::array<double, 256>& table() {
    return units::byte_lookup<units::domain::square_law_power>();
  }
};

/// @brief Linear-power (envelope) detector, `10^(b/20)`.
struct linear_law {
  static constexpr bool is_monotone = true;  ///< allows the 8-bit histogram fast paths
  [[nodiscard]] static double power(double b) noexcept { return std::pow(10.0, b / 20.0); }
  [[nodiscard]] static const std::array<double, 256>& table() {
    return units::byte_lookup<units::domain::linear_power>();
  }
};

/// @brief Log detector: the sample in dB, `b/2`.
struct log_law {
  static constexpr bool is_monotone = true;  ///< allows the 8-bit histogram fast paths
  [[nodiscard]] static double power(double b) noexcept { return b / 2.0; }
  [[nodiscard]] static const std::array<double, 256>& table() {
    return units::byte_lookup<units::domain::decibel>();
  }
};

}  // namespace radar_extract::cfar
