// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <radar_extract/detail/simd/batch.hpp>

namespace radar_extract::detail::simd {

/// Bit k of the result is lane k of `m` (xsimd 8.1 has no mask-to-bits). One movemask on
/// SSE2 and AVX2 registers, a store and a loop elsewhere.
template <class T, class A>
[[nodiscard]] inline std::uint64_t bits(const xsimd::batch_bool<T, A>& m) noexcept {
  using reg = typename xsimd::batch_bool<T, A>::register_type;
  constexpr std::size_t n = xsimd::batch_bool<T, A>::size;
#if XSIMD_WITH_AVX2
  if constexpr (sizeof(reg) == 32) {
    const reg r = m;
    if constexpr (std::is_same_v<T, float>) {
      return static_cast<std::uint32_t>(_mm256_movemask_ps(r));
    } else if constexpr (std::is_same_v<T, double>) {
      return static_cast<std::uint32_t>(_mm256_movemask_pd(r));
    } else if constexpr (sizeof(T) == 1) {
      return static_cast<std::uint32_t>(_mm256_movemask_epi8(r));
    } else if constexpr (sizeof(T) == 2) {
      // in-lane pack: lanes 0-7 land in bytes 0-7, lanes 8-15 in bytes 16-23
      const auto b = static_cast<std::uint32_t>(
          _mm256_movemask_epi8(_mm256_packs_epi16(r, _mm256_setzero_si256())));
      return (b & 0xFFU) | ((b >> 8) & 0xFF00U);
    } else if constexpr (sizeof(T) == 4) {
      return static_cast<std::uint32_t>(_mm256_movemask_ps(_mm256_castsi256_ps(r)));
    } else {
      return static_cast<std::uint32_t>(_mm256_movemask_pd(_mm256_castsi256_pd(r)));
    }
  }
#endif
#if XSIMD_WITH_SSE2
  if constexpr (sizeof(reg) == 16) {
    const reg r = m;
    if constexpr (std::is_same_v<T, float>) {
      return static_cast<std::uint32_t>(_mm_movemask_ps(r));
    } else if constexpr (std::is_same_v<T, double>) {
      return static_cast<std::uint32_t>(_mm_movemask_pd(r));
    } else if constexpr (sizeof(T) == 1) {
      return static_cast<std::uint32_t>(_mm_movemask_epi8(r));
    } else if constexpr (sizeof(T) == 2) {
      return static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_packs_epi16(r, _mm_setzero_si128())));
    } else if constexpr (sizeof(T) == 4) {
      return static_cast<std::uint32_t>(_mm_movemask_ps(_mm_castsi128_ps(r)));
    } else {
      return static_cast<std::uint32_t>(_mm_movemask_pd(_mm_castsi128_pd(r)));
    }
  }
#endif
  bool lane[n];
  m.store_unaligned(lane);
  std::uint64_t out = 0;
  for (std::size_t k = 0; k < n; ++k) out |= static_cast<std::uint64_t>(lane[k] ? 1U : 0U) << k;
  return out;
}

}  // namespace radar_extract::detail::simd
