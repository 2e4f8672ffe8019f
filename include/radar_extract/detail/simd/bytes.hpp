// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Unsigned small-integer operations the byte kernels need and xsimd 8.1 lacks or emulates:
// its unsigned byte max/min/compare on SSE2 go through signed compares and selects (~7
// instructions) although SSE2 has them; widening in element order, the unsigned high
// multiply and the byte sums have no xsimd 8.1 form. Each is one instruction or two on SSE2
// and AVX2 registers and a plain loop on other architectures.
#include <array>
#include <cstddef>
#include <cstdint>

#include <radar_extract/detail/simd/batch.hpp>
#include <radar_extract/detail/simd/bits.hpp>

namespace radar_extract::detail::simd {

/// max(a, b) per byte (native on SSE2 and AVX2; xsimd 8.1 emulates it).
template <class A>
[[nodiscard]] inline xsimd::batch<std::uint8_t, A> max_u8(
    const xsimd::batch<std::uint8_t, A>& a, const xsimd::batch<std::uint8_t, A>& b) noexcept {
  using reg = typename xsimd::batch<std::uint8_t, A>::register_type;
#if XSIMD_WITH_AVX2
  if constexpr (sizeof(reg) == 32) return _mm256_max_epu8(a, b);
#endif
#if XSIMD_WITH_SSE2
  if constexpr (sizeof(reg) == 16) return _mm_max_epu8(a, b);
#endif
  return xsimd::ssub(a, b) + b;
}

/// min(a, b) per byte.
template <class A>
[[nodiscard]] inline xsimd::batch<std::uint8_t, A> min_u8(
    const xsimd::batch<std::uint8_t, A>& a, const xsimd::batch<std::uint8_t, A>& b) noexcept {
  using reg = typename xsimd::batch<std::uint8_t, A>::register_type;
#if XSIMD_WITH_AVX2
  if constexpr (sizeof(reg) == 32) return _mm256_min_epu8(a, b);
#endif
#if XSIMD_WITH_SSE2
  if constexpr (sizeof(reg) == 16) return _mm_min_epu8(a, b);
#endif
  return a - xsimd::ssub(a, b);
}

/// a >= b per byte: min(a, b) == b.
template <class A>
[[nodiscard]] inline xsimd::batch_bool<std::uint8_t, A> at_least_u8(
    const xsimd::batch<std::uint8_t, A>& a, const xsimd::batch<std::uint8_t, A>& b) noexcept {
  return min_u8(a, b) == b;
}

/// Unsigned lanes twice as wide as T (the lanes `widen` makes).
template <class T>
struct wider;
template <>
struct wider<std::uint8_t> {
  using type = std::uint16_t;
};
template <>
struct wider<std::uint16_t> {
  using type = std::uint32_t;
};

/// The low (High = false) or high half of the unsigned 8- or 16-bit lanes of `v`,
/// zero-extended to twice their width, in element order (xsimd 8.1's AVX2 zip works within
/// 128-bit lanes).
template <bool High, class T, class A>
[[nodiscard]] inline xsimd::batch<typename wider<T>::type, A> widen(
    const xsimd::batch<T, A>& v) noexcept {
  using W = typename wider<T>::type;
  using reg = typename xsimd::batch<T, A>::register_type;
#if XSIMD_WITH_AVX2
  if constexpr (sizeof(reg) == 32) {
    const __m128i half = High ? _mm256_extracti128_si256(v, 1) : _mm256_castsi256_si128(v);
    if constexpr (sizeof(T) == 1) {
      return _mm256_cvtepu8_epi16(half);
    } else {
      return _mm256_cvtepu16_epi32(half);
    }
  }
#endif
#if XSIMD_WITH_SSE2
  if constexpr (sizeof(reg) == 16) {
    const __m128i zero = _mm_setzero_si128();
    if constexpr (sizeof(T) == 1) {
      return High ? _mm_unpackhi_epi8(v, zero) : _mm_unpacklo_epi8(v, zero);
    } else {
      return High ? _mm_unpackhi_epi16(v, zero) : _mm_unpacklo_epi16(v, zero);
    }
  }
#endif
  constexpr std::size_t n = xsimd::batch<W, A>::size;
  alignas(64) T b[2 * n];
  alignas(64) W w[n];
  v.store_aligned(b);
  for (std::size_t k = 0; k < n; ++k) w[k] = b[(High ? n : 0) + k];
  return xsimd::batch<W, A>::load_aligned(w);
}

/// Bits of two 16-bit lane masks, `lo` for the first half of the elements and `hi` for the
/// second (the halves `widen` made of bytes): bit k for element k.
template <class A>
[[nodiscard]] inline std::uint64_t bits_of_halves(
    const xsimd::batch_bool<std::uint16_t, A>& lo,
    const xsimd::batch_bool<std::uint16_t, A>& hi) noexcept {
  constexpr std::size_t n = xsimd::batch_bool<std::uint16_t, A>::size;
  return bits(lo) | (bits(hi) << n);
}

/// floor(a * b / 65536) per unsigned 16-bit lane.
template <class A>
[[nodiscard]] inline xsimd::batch<std::uint16_t, A> mulhi_u16(
    const xsimd::batch<std::uint16_t, A>& a, const xsimd::batch<std::uint16_t, A>& b) noexcept {
  using reg = typename xsimd::batch<std::uint16_t, A>::register_type;
#if XSIMD_WITH_AVX2
  if constexpr (sizeof(reg) == 32) return _mm256_mulhi_epu16(a, b);
#endif
#if XSIMD_WITH_SSE2
  if constexpr (sizeof(reg) == 16) return _mm_mulhi_epu16(a, b);
#endif
  constexpr std::size_t n = xsimd::batch<std::uint16_t, A>::size;
  alignas(64) std::uint16_t x[n];
  alignas(64) std::uint16_t y[n];
  a.store_aligned(x);
  b.store_aligned(y);
  for (std::size_t k = 0; k < n; ++k)
    x[k] = static_cast<std::uint16_t>((unsigned{x[k]} * y[k]) >> 16);
  return xsimd::batch<std::uint16_t, A>::load_aligned(x);
}

/// Sums of each group of eight bytes of `v`, one per 64-bit lane (exact).
template <class A>
[[nodiscard]] inline xsimd::batch<std::uint64_t, A> sum8_u8(
    const xsimd::batch<std::uint8_t, A>& v) noexcept {
  using reg = typename xsimd::batch<std::uint8_t, A>::register_type;
#if XSIMD_WITH_AVX2
  if constexpr (sizeof(reg) == 32) return _mm256_sad_epu8(v, _mm256_setzero_si256());
#endif
#if XSIMD_WITH_SSE2
  if constexpr (sizeof(reg) == 16) return _mm_sad_epu8(v, _mm_setzero_si128());
#endif
  constexpr std::size_t n = xsimd::batch<std::uint64_t, A>::size;
  alignas(64) std::uint8_t b[8 * n];
  alignas(64) std::uint64_t s[n];
  v.store_aligned(b);
  for (std::size_t k = 0; k < n; ++k) {
    s[k] = 0;
    for (std::size_t t = 0; t < 8; ++t) s[k] += b[8 * k + t];
  }
  return xsimd::batch<std::uint64_t, A>::load_aligned(s);
}

/// The largest byte of `v`.
template <class A>
[[nodiscard]] inline std::uint8_t reduce_max_u8(const xsimd::batch<std::uint8_t, A>& v) noexcept {
  using reg = typename xsimd::batch<std::uint8_t, A>::register_type;
#if XSIMD_WITH_SSE2
  constexpr bool x86 = sizeof(reg) == 16 || (XSIMD_WITH_AVX2 && sizeof(reg) == 32);
  if constexpr (x86) {
    __m128i x = _mm_setzero_si128();
#if XSIMD_WITH_AVX2
    if constexpr (sizeof(reg) == 32)
      x = _mm_max_epu8(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
#endif
    if constexpr (sizeof(reg) == 16) x = v;
    x = _mm_max_epu8(x, _mm_srli_si128(x, 8));
    x = _mm_max_epu8(x, _mm_srli_si128(x, 4));
    x = _mm_max_epu8(x, _mm_srli_si128(x, 2));
    x = _mm_max_epu8(x, _mm_srli_si128(x, 1));
    return static_cast<std::uint8_t>(_mm_cvtsi128_si32(x) & 0xFF);
  }
#endif
  constexpr std::size_t n = xsimd::batch<std::uint8_t, A>::size;
  alignas(64) std::uint8_t b[n];
  v.store_aligned(b);
  std::uint8_t m = 0;
  for (std::size_t k = 0; k < n; ++k) m = b[k] > m ? b[k] : m;
  return m;
}

/// The sum of the 64-bit lanes of `v` (the total of sum8_u8's partial sums).
template <class A>
[[nodiscard]] inline std::uint64_t reduce_sum_u64(
    const xsimd::batch<std::uint64_t, A>& v) noexcept {
  using reg = typename xsimd::batch<std::uint64_t, A>::register_type;
#if XSIMD_WITH_SSE2
  constexpr bool x86 = sizeof(reg) == 16 || (XSIMD_WITH_AVX2 && sizeof(reg) == 32);
  if constexpr (x86) {
    __m128i x = _mm_setzero_si128();
#if XSIMD_WITH_AVX2
    if constexpr (sizeof(reg) == 32)
      x = _mm_add_epi64(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
#endif
    if constexpr (sizeof(reg) == 16) x = v;
    x = _mm_add_epi64(x, _mm_srli_si128(x, 8));
    return static_cast<std::uint64_t>(_mm_cvtsi128_si64(x));
  }
#endif
  constexpr std::size_t n = xsimd::batch<std::uint64_t, A>::size;
  alignas(64) std::uint64_t b[n];
  v.store_aligned(b);
  std::uint64_t s = 0;
  for (std::size_t k = 0; k < n; ++k) s += b[k];
  return s;
}

/// Lanes [0, n - count) false and [n - count, n) true (count <= lanes): the last `count`
/// lanes, for a final step that reloads the last full batch of a range.
template <class A>
[[nodiscard]] inline xsimd::batch_bool<std::uint8_t, A> last_lanes_u8(std::size_t count) noexcept {
  constexpr std::size_t n = xsimd::batch<std::uint8_t, A>::size;
  static constexpr std::array<std::uint8_t, 2 * n> ramp = [] {
    std::array<std::uint8_t, 2 * n> r{};
    for (std::size_t k = n; k < 2 * n; ++k) r[k] = 0xFF;
    return r;
  }();
  return xsimd::batch<std::uint8_t, A>::load_unaligned(ramp.data() + count) ==
         xsimd::batch<std::uint8_t, A>(std::uint8_t{0xFF});
}

}  // namespace radar_extract::detail::simd
