// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>

#include <radar_extract/detail/simd/batch.hpp>

namespace radar_extract::sim::detail {

/// @brief Receiver compression of one row of powers, in place: `p -> p * sat / (p + sat)`
/// where `p` is above 1 % of `sat` (strong returns approach `sat` instead of clipping); weaker
/// powers are left exact. The batch loop computes the curve everywhere and selects, with the
/// same operations as the scalar tail, so both give the same bits.
inline void compress_powers(float* power, std::size_t n, float sat) noexcept {
  namespace simd = ::radar_extract::detail::simd;
  using batch = simd::batch<float>;
  const float above = 0.01F * sat;
  std::size_t j = 0;
  const batch s(sat);
  const batch a(above);
  for (; j + batch::size <= n; j += batch::size) {
    const batch p = batch::load_unaligned(power + j);
    xsimd::select(p > a, p * s / (p + s), p).store_unaligned(power + j);
  }
  for (; j < n; ++j) {
    const float p = power[j];
    if (p > above) power[j] = p * sat / (p + sat);
  }
}

}  // namespace radar_extract::sim::detail
