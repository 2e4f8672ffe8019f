// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cmath>
#include <concepts>

/// Unit conventions for Navtech samples. A raw sample b is power in half-dB steps:
///   normalised z = b / 255      (what the authors' code feeds its detectors)
///   decibel      = b / 2
///   linear power = 10^(b / 20)  (vtr3's "watts": 10^((b/2)/10))
///   square law   = 10^(b / 10)  (the square-law detector output, what CFAR thresholds)
/// Float scans hold samples on the same byte scale (b as a real number).
namespace radar_extract::units {

/// The domain a detector works in.
enum class domain { raw, normalised, decibel, linear_power, square_law_power };

/// Converts one sample on the byte scale to `d`.
[[nodiscard]] inline double convert(domain d, double b) noexcept {
  switch (d) {
    case domain::raw:
      return b;
    case domain::normalised:
      return b / 255.0;
    case domain::decibel:
      return b / 2.0;
    case domain::linear_power:
      return std::pow(10.0, b / 20.0);
    case domain::square_law_power:
      return std::pow(10.0, b / 10.0);
  }
  return b;
}

/// Inverse of convert(): the byte-scale sample whose value in `d` is `v`.
[[nodiscard]] inline double to_byte_scale(domain d, double v) noexcept {
  switch (d) {
    case domain::raw:
      return v;
    case domain::normalised:
      return v * 255.0;
    case domain::decibel:
      return v * 2.0;
    case domain::linear_power:
      return 20.0 * std::log10(v);
    case domain::square_law_power:
      return 10.0 * std::log10(v);
  }
  return v;
}

[[nodiscard]] inline double byte_to_normalised(double b) noexcept { return b / 255.0; }
[[nodiscard]] inline double byte_to_db(double b) noexcept { return b / 2.0; }
[[nodiscard]] inline double byte_to_linear_power(double b) noexcept {
  return std::pow(10.0, b / 20.0);
}
[[nodiscard]] inline double byte_to_square_law_power(double b) noexcept {
  return std::pow(10.0, b / 10.0);
}
/// A level given in Navtech dB (byte / 2), as the square-law power of that byte:
/// 10^((2 dB) / 10). This is how BFAR's static offset b (dB) enters the power domain.
[[nodiscard]] inline double db_to_square_law_power(double db) noexcept {
  return byte_to_square_law_power(2.0 * db);
}

/// A 256-entry lookup table mapping every 8-bit sample to `d`, in precision T.
template <std::floating_point T>
using byte_table = std::array<T, 256>;

template <std::floating_point T>
[[nodiscard]] byte_table<T> make_byte_table(domain d) {
  byte_table<T> table{};
  for (int b = 0; b < 256; ++b) table[static_cast<unsigned>(b)] = static_cast<T>(convert(d, b));
  return table;
}

/// The shared, lazily built table for `D` (thread-safe static initialisation).
template <domain D, std::floating_point T = double>
[[nodiscard]] const byte_table<T>& byte_lookup() {
  static const byte_table<T> table = make_byte_table<T>(D);
  return table;
}

}  // namespace radar_extract::units
