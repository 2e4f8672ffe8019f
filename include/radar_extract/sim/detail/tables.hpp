// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include <radar_extract/detail/simd/batch.hpp>

/// Lookup tables that keep transcendental functions out of the per-cell loops.
namespace radar_extract::sim::detail {

/// atan2 to about 1e-6 rad (octant reduction and a minimax polynomial), for bucketing.
[[nodiscard]] inline double fast_atan2(double y, double x) noexcept {
  const double ax = std::abs(x), ay = std::abs(y);
  const double mx = std::max(ax, ay);
  if (mx == 0.0) return 0.0;
  const double z = std::min(ax, ay) / mx;
  const double z2 = z * z;
  double a =
      z * (0.99997726 +
           z2 * (-0.33262347 +
                 z2 * (0.19354346 + z2 * (-0.11643287 + z2 * (0.05265332 + z2 * -0.01172120)))));
  if (ay > ax) a = std::numbers::pi / 2 - a;
  if (x < 0.0) a = std::numbers::pi - a;
  return y < 0.0 ? -a : a;
}

/// Inverse CDF of the unit exponential at 4096 cell midpoints: `table[k] = -ln(1-(k+0.5)/4096)`.
inline const std::array<float, 4096>& exponential_table() {
  static const std::array<float, 4096> table = [] {
    std::array<float, 4096> t{};
    for (std::size_t k = 0; k < t.size(); ++k)
      t[k] = static_cast<float>(-std::log(1.0 - (static_cast<double>(k) + 0.5) / 4096.0));
    return t;
  }();
  return table;
}

/// @brief Maps linear power in counts to the output byte: counts are rounded to integers
/// (the sensor's integer FFT power), then byte = round(20*log10(counts)), clamped to 255.
/// Small powers index a table by their rounded count; larger ones by the float's exponent and
/// top 8 mantissa bits (relative step 0.4 %, i.e. 0.03 byte). Both share one table: the
/// large powers' indices start far above the 1024 small counts.
class quantiser {
 public:
  /// Powers below this are rounded to a count.
  static constexpr float small_limit = 1023.5F;
  static_assert((std::bit_cast<std::uint32_t>(small_limit) >> 15U) >= 1024U,
                "the large powers' indices must not overlap the small counts");

  quantiser() {
    for (std::size_t k = 0; k < table_.size(); ++k) {
      // The middle of the float interval with these top bits.
      const auto bits = static_cast<std::uint32_t>((k << 15U) | 0x4000U);
      const float v = std::bit_cast<float>(bits);
      table_[k] = std::isfinite(v) ? exact(static_cast<double>(v)) : std::uint8_t{255};
    }
    for (std::size_t n = 0; n < 1024; ++n) table_[n] = exact(static_cast<double>(n));
  }
  /// The exact rule (the reference the tables reproduce).
  [[nodiscard]] static std::uint8_t exact(double power) noexcept {
    const double n = std::floor(power + 0.5);
    if (!(n >= 1.0)) return 0;
    const double b = std::round(20.0 * std::log10(n));
    return static_cast<std::uint8_t>(std::clamp(b, 0.0, 255.0));
  }
  /// Table index of a non-negative finite power.
  [[nodiscard]] static std::uint32_t index_of(float power) noexcept {
    return power < small_limit ? static_cast<std::uint32_t>(power + 0.5F)
                               : std::bit_cast<std::uint32_t>(power) >> 15U;
  }
  /// Byte of a non-negative finite power.
  [[nodiscard]] std::uint8_t byte_of(float power) const noexcept { return table_[index_of(power)]; }
  /// `out[j] = byte_of(power[j])` for j < n; `index` is scratch of n values. The indices are
  /// formed in batches (for non-negative floats the order of the bits is the order of the
  /// values, so the small/large choice is an integer compare), then looked up.
  void bytes_of(const float* power, std::uint8_t* out, std::size_t n,
                std::int32_t* index) const noexcept {
    namespace simd = ::radar_extract::detail::simd;
    using floats = simd::batch<float>;
    using ints = simd::batch<std::int32_t>;
    constexpr auto limit_bits =
        static_cast<std::int32_t>(std::bit_cast<std::uint32_t>(small_limit));
    const ints limit(limit_bits);
    const floats half(0.5F);
    std::size_t j = 0;
    for (; j + floats::size <= n; j += floats::size) {
      const floats p = floats::load_unaligned(power + j);
      const ints bits = xsimd::bitwise_cast<ints>(p);
      const ints small = xsimd::batch_cast<std::int32_t>(p + half);
      xsimd::select(bits < limit, small, bits >> 15).store_unaligned(index + j);
    }
    for (; j < n; ++j) index[j] = static_cast<std::int32_t>(index_of(power[j]));
    for (std::size_t i = 0; i < n; ++i) out[i] = table_[static_cast<std::uint32_t>(index[i])];
  }
  static const quantiser& instance() {
    static const quantiser q;
    return q;
  }

 private:
  std::array<std::uint8_t, 65536> table_{};
};

/// @brief The range response sampled at `phases` sub-bin offsets: a Gaussian main lobe of
/// -3 dB width `lobe_bins` plus an exponential skirt; `taps` on each side of the centre bin.
struct range_kernel {
  int half = 0;                ///< taps on each side
  int phases = 16;             ///< sub-bin offsets
  std::vector<float> weights;  ///< [phase][2*half+1]

  range_kernel() = default;
  range_kernel(double lobe_bins, double skirt_db, double skirt_bins) {
    const double sigma = lobe_bins / 2.3548;
    const double skirt = std::pow(10.0, skirt_db / 10.0);
    half = static_cast<int>(std::ceil(std::max(3.0 * sigma, skirt_bins * std::log(skirt * 1e4))));
    half = std::clamp(half, 1, 64);
    const auto w = static_cast<std::size_t>(2 * half + 1);
    weights.assign(static_cast<std::size_t>(phases) * w, 0.0F);
    for (int ph = 0; ph < phases; ++ph) {
      const double frac = (static_cast<double>(ph) + 0.5) / phases - 0.5;  // [-0.5, 0.5)
      for (int t = -half; t <= half; ++t) {
        const double d = static_cast<double>(t) - frac;
        const double v = std::exp(-0.5 * d * d / (sigma * sigma)) +
                         skirt * std::exp(-std::abs(d) / skirt_bins) * (1.0 - std::exp(-d * d));
        weights[static_cast<std::size_t>(ph) * w + static_cast<std::size_t>(t + half)] =
            static_cast<float>(v);
      }
    }
  }
  /// The weights for a return at fractional bin `bin` (centre tap = nearest bin).
  [[nodiscard]] const float* at_phase(int phase) const noexcept {
    return weights.data() +
           static_cast<std::size_t>(phase) * static_cast<std::size_t>(2 * half + 1);
  }
};

}  // namespace radar_extract::sim::detail
