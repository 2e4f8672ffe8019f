// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace radar_extract::cfar::detail {

/// @brief OpenCV's `cv::exp` on float (hal `exp32f`, OpenCV 4.x), reimplemented without
/// OpenCV: x is scaled by 64/ln 2 and rounded to an integer n (to nearest, even), 2^(n/64) is
/// a power of two times a 64-entry table, and the remaining fraction goes through OpenCV's
/// degree-4 polynomial evaluated with fused multiply-adds — the vector path an x86-64 build
/// with AVX2 (which implies FMA3 in OpenCV) dispatches to. Bit-exact against cv::exp there
/// (tests/oracle/opencv_numerics.cpp); its rounding differs from std::exp in the last bit.
[[nodiscard]] inline float opencv_exp32f(float x) noexcept {
  constexpr double a0 = .9670371139572337719125840413672004409288e-2;
  constexpr auto a4 = static_cast<float>(1.000000000000002438532970795181890933776 / a0);
  constexpr auto a3 = static_cast<float>(.6931471805521448196800669615864773144641 / a0);
  constexpr auto a2 = static_cast<float>(.2402265109513301490103372422686535526573 / a0);
  constexpr auto a1 = static_cast<float>(.5550339366753125211915322047004666939128e-1 / a0);
  constexpr double prescale = 1.4426950408889634073599246810019 * 64;
  constexpr double max_val = 3000.0 * 64;
  constexpr auto lo = static_cast<float>(-max_val / prescale);
  constexpr auto hi = static_cast<float>(max_val / prescale);
  x = std::min(std::max(x, lo), hi) * static_cast<float>(prescale);
  const auto n = static_cast<int>(std::nearbyint(x));
  const float f = (x - static_cast<float>(n)) * static_cast<float>(1.0 / 64);
  const auto table = static_cast<float>(std::exp2((n & 63) / 64.0) * a0);
  const int e = std::clamp((n >> 6) + 127, 0, 255);
  const float scale = std::bit_cast<float>(static_cast<std::uint32_t>(e) << 23);
  float p = f + a1;
  p = std::fma(p, f, a2);
  p = std::fma(p, f, a3);
  p = std::fma(p, f, a4);
  return p * (table * scale);
}

/// @brief The square-law power of one byte-scale sample as the authors' code computes it
/// (float, OpenCV): `z = sample / 255` (their loader), `x = z * float(255/20 ln 10)`
/// (`Mat * scalar`), `W = cv::exp(x)`, `P = W * W` (`cv::pow(W, 2)`).
[[nodiscard]] inline float authors_square_law_power(float sample) noexcept {
  constexpr auto factor = static_cast<float>(255.0 / 20.0 * std::numbers::ln10);
  const float w = opencv_exp32f(sample / 255.0F * factor);
  return w * w;
}

/// @brief The authors' test of a cell against a scaled clutter power (OS-CFAR as coded):
/// `const float thres = T * stat` with `stat` their float Z as a double, then
/// `P_cut > thres` in float.
[[nodiscard]] inline bool authors_exceeds_scaled(float cut, float z, double scale) noexcept {
  const auto thres = static_cast<float>(scale * static_cast<double>(z));
  return cut > thres;
}

/// Relative distance |P_cut - T*Z| (exact powers) beyond which the authors' float test
/// decides like the exact one: their powers lie within 5e-6 (relative) of 10^(b/10)
/// (tests/cfar/detail/authors_power.cpp checks every byte), `thres` adds one float rounding,
/// so 1e-4 leaves a margin of ten; byte levels are 12 % apart, so at most one level per CUT
/// falls inside. Only cells inside this band need the emulation.
inline constexpr double authors_tie_band = 1e-4;

/// @brief authors_square_law_power() of every byte. Within a few float ulps of 10^(b/10);
/// those ulps decide the exact ties of thresholds such as T = 1000 (= 30 byte steps).
[[nodiscard]] inline const std::array<float, 256>& authors_square_law_powers() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (std::size_t b = 0; b < 256; ++b) t[b] = authors_square_law_power(static_cast<float>(b));
    return t;
  }();
  return table;
}

}  // namespace radar_extract::cfar::detail
