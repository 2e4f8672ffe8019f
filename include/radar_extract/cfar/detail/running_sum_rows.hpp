// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The authors' running sums of eight rows at once, one row per lane, for a DividedSumEstimator
// under a LinearRule (strategy/running_sums.hpp). Each lane does the per-cell definition's
// additions in its order (`s = s + in - out` per half), so the sums are the definition's own;
// only the division is replaced: S ~ (combined sums) * (T / divisor) + b decides every cell
// farther than reciprocal_band from its CUT, and the cells within it are handed to `exact`,
// which decides them with the estimator's `from_sums` on the same sums (the definition).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/detail/byte_power.hpp>
#include <radar_extract/cfar/reference_cells.hpp>
#include <radar_extract/detail/simd/batch.hpp>
#include <radar_extract/detail/simd/bits.hpp>
#include <radar_extract/detail/simd/cpu.hpp>
#include <radar_extract/detail/simd/prefetch.hpp>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace radar_extract::cfar::detail {

/// Rows whose sums advance together; their power is interleaved, `q[sum_rows * j + r]`. Eight:
/// one row per lane of an AVX-512 register (two AVX2 registers), so that a step's additions, a
/// serial chain per row, cover eight cells (four left the kernel bound by the chain's latency).
inline constexpr std::size_t sum_rows = 8;

/// Per CUT, one bit per row (bit r: row r), as running_sum_rows writes its states.
using row_bits = std::uint8_t;
static_assert(sum_rows == 8 * sizeof(row_bits));

/// Relative band around the approximate threshold within which a cell is decided exactly.
/// The approximation differs from the exact S by at most ~7 ulp of |T*Z| + |b| (one rounding
/// each for T/divisor, the product, and the offset's addition, against three in the exact
/// S), i.e. below 1e-15; the band is 1000 times wider.
inline constexpr double reciprocal_band = 1e-12;

/// What the kernel needs of the detector: the window, `T / divisor`, and the rule's offset.
/// With `bracket` (set by with_bracket, which proves it exact for the values the rows hold),
/// the AVX-512 and AVX2 bodies decide from two fused products instead of the band test:
/// `A = num * low + b`, `B = num * high + b`, a cell is sure when the CUT is above both or
/// neither, and then detected when it is above A.
struct sum_rows_form {
  std::size_t guard = 0;
  std::size_t cells = 0;
  double factor = 1.0;  ///< T / divisor (rounded once)
  double offset = 0.0;  ///< b
  bool bracket = false;
  double low = 0.0;   ///< factor * (1 - bracket_width), rounded
  double high = 0.0;  ///< factor * (1 + bracket_width), rounded
};

/// Relative width of the bracket's factors around T / divisor: far more than the three
/// roundings (T / divisor, num / divisor, T * z) it must cover, and far less than any gap
/// between a CUT and its threshold that the band test would have called sure.
inline constexpr double bracket_width = 0x1p-40;

/// `f` with the bracket set when it is exact for rows whose every power is one of `values`
/// (the law's byte table), rows of at most `bins` bins, the rule `cut > T * (num / divisor)
/// + b` (T = `scale`). The definition's threshold is `S = fl(fl(T * fl(num / divisor)) + b)`.
/// Without underflow or overflow, `fl(T * fl(num / divisor))` lies within a relative 3u (u
/// = 2^-53) of the real `num * T / divisor`, so between the real `num * low` and `num *
/// high` (whichever is smaller, for either sign of num and T); rounding is monotone, so S
/// lies between A and B (each one rounding of its real value), and a CUT above both, or
/// above neither, is decided as S decides it. No underflow: every running sum is a sum of
/// the values, so a multiple of the ulp of the smallest non-zero |value| (rounding keeps
/// that), hence 0 or at least that ulp, and the check keeps num / divisor and T * z normal.
/// No overflow: |num| is at most twice (4 bins + 4 cells + 8) times the largest |value|.
/// Any value not finite, T = 0 or not finite, b not finite: no bracket (the band test).
[[nodiscard]] inline sum_rows_form with_bracket(sum_rows_form f, const double* values,
                                                std::size_t count, std::size_t bins, double scale,
                                                double divisor) noexcept {
  double smallest = 0.0;  // non-zero |value|
  double largest = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const double v = std::abs(values[k]);
    if (!std::isfinite(v)) return f;
    if (v != 0.0 && (smallest == 0.0 || v < smallest)) smallest = v;
    largest = std::max(largest, v);
  }
  if (smallest == 0.0) smallest = 1.0;  // (all zero: every sum is 0, exactly)
  const double t = std::abs(scale);
  if (!(t > 0.0) || !std::isfinite(t) || !std::isfinite(f.offset) || !(divisor >= 1.0) ||
      !std::isfinite(divisor))
    return f;
  const double sums =
      largest * 2.0 * (4.0 * static_cast<double>(bins) + 4.0 * static_cast<double>(f.cells) + 8.0);
  const double tiny = std::ldexp(1.0, -1000);
  const double huge = std::ldexp(1.0, 1000);
  if (std::ldexp(smallest, -54) * std::min(1.0, t) / divisor < tiny ||
      sums * std::max(1.0, 2.0 * t) > huge || std::abs(f.offset) > huge)
    return f;
  f.bracket = true;
  f.low = f.factor * (1.0 - bracket_width);
  f.high = f.factor * (1.0 + bracket_width);
  return f;
}

/// The bins a kernel call makes itself, from 8-bit samples: with `table` set, the bin each
/// step's lead sum takes in (bin guard + cells past its CUT) is not read from q but made from
/// `bytes` (the samples, interleaved and indexed as q: `bytes[sum_rows * j + r]`) through the
/// law's table, stored into q for the later steps' reads and added at once. Making the power
/// inside the kernel puts its loads in the slots the sums' serial chains leave idle, and the
/// bin is added from the register it was made in (docs/performance.md, "CA family: the power
/// made inside the sums kernel", "... the entering bin from one byte pointer").
struct level_source {
  const double* table = nullptr;        ///< the law's 256 powers; null: q holds every bin
  const std::uint8_t* bytes = nullptr;  ///< interleaved samples, at q's CUT 0
};

/// The interleaved samples q[sum_rows * (j - b0) + r] = in[r][j] of bins [b0, b1): with SSE2
/// an 8 x 16 byte transpose per sixteen bins (three rounds of unpacks), else bin by bin.
inline void interleave_bytes(const std::array<const std::uint8_t*, sum_rows>& in, std::size_t b0,
                             std::size_t b1, std::uint8_t* q) noexcept {
  std::size_t j = b0;
#if defined(__SSE2__)
  static_assert(sum_rows == 8);
  const auto load = [&](std::size_t r) {
    return _mm_loadu_si128(reinterpret_cast<const __m128i*>(in[r] + j));
  };
  for (; j + 16 <= b1; j += 16) {
    __m128i a[8];  // rows 2h, 2h + 1 in 16-bit pairs: bins 0-7 (a[2h]), 8-15
    for (std::size_t h = 0; h < 4; ++h) {
      const __m128i x = load(2 * h);
      const __m128i y = load(2 * h + 1);
      a[2 * h] = _mm_unpacklo_epi8(x, y);
      a[2 * h + 1] = _mm_unpackhi_epi8(x, y);
    }
    __m128i b[8];  // rows 0-3 (b[k]) and 4-7 (b[4 + k]) of bins 4k .. 4k + 3
    for (std::size_t h = 0; h < 8; h += 4) {
      b[h] = _mm_unpacklo_epi16(a[h], a[h + 2]);
      b[h + 1] = _mm_unpackhi_epi16(a[h], a[h + 2]);
      b[h + 2] = _mm_unpacklo_epi16(a[h + 1], a[h + 3]);
      b[h + 3] = _mm_unpackhi_epi16(a[h + 1], a[h + 3]);
    }
    auto* d = reinterpret_cast<__m128i*>(q + sum_rows * (j - b0));
    for (std::size_t k = 0; k < 4; ++k) {
      _mm_storeu_si128(d + 2 * k, _mm_unpacklo_epi32(b[k], b[4 + k]));
      _mm_storeu_si128(d + 2 * k + 1, _mm_unpackhi_epi32(b[k], b[4 + k]));
    }
  }
#endif
  for (; j < b1; ++j)
    for (std::size_t r = 0; r < sum_rows; ++r) q[sum_rows * (j - b0) + r] = in[r][j];
}

/// Offsets (in doubles) of the bins entering and leaving each half sum, from the CUT's.
struct sum_offsets {
  std::ptrdiff_t lag_in;
  std::ptrdiff_t lag_out;
  std::ptrdiff_t lead_in;
  std::ptrdiff_t lead_out;
};

/// The combination of the half sums, as the estimators' `from_sums` writes it. On x86
/// (SSE2/AVX max/min: `a > b ? a : b`, `a < b ? a : b`) xsimd::max(lead, lag) is exactly
/// std::max(lag, lead), NaN and signed zeros included; likewise for min.
template <half_sums Combine, class V>
[[nodiscard]] inline V combine_half_sums(const V& lag, const V& lead) noexcept {
  if constexpr (Combine == half_sums::added) {
    return lag + lead;
  } else if constexpr (Combine == half_sums::greater) {
    if constexpr (std::is_same_v<V, double>) {
      return std::max(lag, lead);
    } else {
      return xsimd::max(lead, lag);
    }
  } else {
    if constexpr (std::is_same_v<V, double>) {
      return std::min(lag, lead);
    } else {
      return xsimd::min(lead, lag);
    }
  }
}

#if defined(__x86_64__) || defined(__i386__)
// The AVX-512 and AVX2 bodies below have the same shape but are written twice on purpose: a
// run-time-chosen body must itself carry its `target` attribute, because g++ 12 and clang 14
// both refuse to inline an intrinsic (or an always_inline wrapper of one, the way to write
// one body over register types) into a function compiled without that target ("inlining
// failed ... target specific option mismatch" / "requires target feature"), and a target
// attribute cannot depend on a template parameter. xsimd 8.1's AVX2/AVX-512 batch types exist
// only in translation units built with -mavx2 / -mavx512f (detail/simd/batch.hpp), so they
// cannot be that parameter either. One shared body would need a macro or a header included
// twice; two short bodies are the simpler of the three.

/// AVX-512 body of running_sum_rows' batch loop: the eight rows in one register, the same
/// sums per lane. Runs from step i and returns after the first step with a lane outside the
/// sure decisions (its bits in `unsure`, the sums stored after it) or at m. With `Make`, each
/// step makes its entering lead bin from `levels` (level_source; its eight bytes in one load,
/// split in registers: on Zen 4 the step is bound by its loads, not its arithmetic; the AVX2
/// body keeps eight byte loads, fewer instructions). With `Bracket`, a lane is
/// sure when its CUT is above both or neither of `num * low + b` and `num * high + b`
/// (sum_rows_form::bracket: two fused products and two compares), else when it is farther
/// than the band from `num * factor + b`.
template <half_sums Combine, bool Skip, bool Make, bool Bracket>
__attribute__((target("avx512f"))) inline std::size_t running_sum_rows_avx512(
    double* q, level_source levels, std::size_t i, std::size_t m, sum_offsets o,
    const double* constants, double* lag_sums, double* lead_sums, row_bits* detected,
    row_bits* skipped, std::uint64_t& unsure) noexcept {
  static_assert(sum_rows == 8);
  // No lambdas here: they would not inherit the target attribute.
  const __m512d factor = _mm512_set1_pd(constants[0]);
  const __m512d offset = _mm512_set1_pd(constants[1]);
  const __m512d band = _mm512_set1_pd(constants[2]);
  const __m512d floor = _mm512_set1_pd(constants[3]);
  const __m512d low = _mm512_set1_pd(constants[4]);
  const __m512d high = _mm512_set1_pd(constants[5]);
  const double* table = levels.table;
  __m512d lag = _mm512_loadu_pd(lag_sums);
  __m512d lead = _mm512_loadu_pd(lead_sums);
  unsure = 0;
  for (; i < m; ++i) {
    double* c = q + sum_rows * i;
    __m512d in;
    if constexpr (Make) {
      std::uint64_t e = 0;  // the entering bin's eight bytes
      std::memcpy(&e, levels.bytes + sum_rows * i + o.lead_in, 8);
      in = _mm512_set_pd(table[e >> 56], table[(e >> 48) & 0xFFU], table[(e >> 40) & 0xFFU],
                         table[(e >> 32) & 0xFFU], table[(e >> 24) & 0xFFU],
                         table[(e >> 16) & 0xFFU], table[(e >> 8) & 0xFFU], table[e & 0xFFU]);
      _mm512_storeu_pd(c + o.lead_in, in);
    } else {
      in = _mm512_loadu_pd(c + o.lead_in);
    }
    lag = _mm512_sub_pd(_mm512_add_pd(lag, _mm512_loadu_pd(c + o.lag_in)),
                        _mm512_loadu_pd(c + o.lag_out));
    lead = _mm512_sub_pd(_mm512_add_pd(lead, in), _mm512_loadu_pd(c + o.lead_out));
    __m512d num;
    if constexpr (Combine == half_sums::added) {
      num = _mm512_add_pd(lag, lead);
    } else if constexpr (Combine == half_sums::greater) {
      num = _mm512_mask_max_pd(lag, 0xFF, lead,
                               lag);  // (masked: g++ 12 warns on the plain one)
    } else {
      num = _mm512_mask_min_pd(lag, 0xFF, lead, lag);
    }
    const __m512d cut = _mm512_loadu_pd(c);
    __mmask8 det = 0;
    __mmask8 open = 0;
    if constexpr (Bracket) {
      det = _mm512_cmp_pd_mask(cut, _mm512_fmadd_pd(num, low, offset), _CMP_GT_OQ);
      open = static_cast<__mmask8>(
          det ^ _mm512_cmp_pd_mask(cut, _mm512_fmadd_pd(num, high, offset), _CMP_GT_OQ));
    } else {
      const __m512d t = _mm512_mul_pd(num, factor);
      const __m512d s = _mm512_add_pd(t, offset);
      det = _mm512_cmp_pd_mask(cut, s, _CMP_GT_OQ);
      const __m512d w = _mm512_add_pd(_mm512_mul_pd(_mm512_abs_pd(t), band), floor);
      // (not sure: |CUT - S'| not above the band, NaN included)
      open = _mm512_cmp_pd_mask(_mm512_abs_pd(_mm512_sub_pd(cut, s)), w, _CMP_NGT_UQ);
    }
    if constexpr (Skip) {
      const __mmask8 below = _mm512_cmp_pd_mask(cut, offset, _CMP_LT_OQ);
      det = static_cast<__mmask8>(det & ~below);
      skipped[i] = static_cast<row_bits>(below);
    }
    detected[i] = static_cast<row_bits>(det);
    if (open != 0) {
      unsure = open;
      ++i;
      break;
    }
  }
  _mm512_storeu_pd(lag_sums, lag);
  _mm512_storeu_pd(lead_sums, lead);
  return i;
}

/// AVX2 body of running_sum_rows' batch loop: rows 0-3 and 4-7 in two registers, otherwise as
/// the AVX-512 body.
template <half_sums Combine, bool Skip, bool Make, bool Bracket>
__attribute__((target("avx2,fma"))) inline std::size_t running_sum_rows_avx2(
    double* q, level_source levels, std::size_t i, std::size_t m, sum_offsets o,
    const double* constants, double* lag_sums, double* lead_sums, row_bits* detected,
    row_bits* skipped, std::uint64_t& unsure) noexcept {
  static_assert(sum_rows == 8);
  const __m256d factor = _mm256_set1_pd(constants[0]);
  const __m256d offset = _mm256_set1_pd(constants[1]);
  const __m256d band = _mm256_set1_pd(constants[2]);
  const __m256d floor = _mm256_set1_pd(constants[3]);
  const __m256d low = _mm256_set1_pd(constants[4]);
  const __m256d high = _mm256_set1_pd(constants[5]);
  const __m256d sign = _mm256_set1_pd(-0.0);
  const double* table = levels.table;
  __m256d lag[2] = {_mm256_loadu_pd(lag_sums), _mm256_loadu_pd(lag_sums + 4)};
  __m256d lead[2] = {_mm256_loadu_pd(lead_sums), _mm256_loadu_pd(lead_sums + 4)};
  unsure = 0;
  for (; i < m; ++i) {
    unsigned det = 0;
    unsigned sure = 0;
    unsigned below = 0;
    for (int h = 0; h < 2; ++h) {
      double* c = q + sum_rows * i + 4 * h;
      __m256d in;
      if constexpr (Make) {
        const std::uint8_t* b = levels.bytes + sum_rows * i + 4 * h + o.lead_in;
        in = _mm256_set_pd(table[b[3]], table[b[2]], table[b[1]], table[b[0]]);
        _mm256_storeu_pd(c + o.lead_in, in);
      } else {
        in = _mm256_loadu_pd(c + o.lead_in);
      }
      lag[h] = _mm256_sub_pd(_mm256_add_pd(lag[h], _mm256_loadu_pd(c + o.lag_in)),
                             _mm256_loadu_pd(c + o.lag_out));
      lead[h] = _mm256_sub_pd(_mm256_add_pd(lead[h], in), _mm256_loadu_pd(c + o.lead_out));
      __m256d num;
      if constexpr (Combine == half_sums::added) {
        num = _mm256_add_pd(lag[h], lead[h]);
      } else if constexpr (Combine == half_sums::greater) {
        num = _mm256_max_pd(lead[h], lag[h]);
      } else {
        num = _mm256_min_pd(lead[h], lag[h]);
      }
      const __m256d cut = _mm256_loadu_pd(c);
      const int shift = 4 * h;
      if constexpr (Bracket) {
        const auto a = static_cast<unsigned>(
            _mm256_movemask_pd(_mm256_cmp_pd(cut, _mm256_fmadd_pd(num, low, offset), _CMP_GT_OQ)));
        const auto b = static_cast<unsigned>(
            _mm256_movemask_pd(_mm256_cmp_pd(cut, _mm256_fmadd_pd(num, high, offset), _CMP_GT_OQ)));
        det |= a << shift;
        sure |= (~(a ^ b) & 0xFU) << shift;
      } else {
        const __m256d t = _mm256_mul_pd(num, factor);
        const __m256d s = _mm256_add_pd(t, offset);
        det |= static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(cut, s, _CMP_GT_OQ)))
               << shift;
        const __m256d w = _mm256_add_pd(_mm256_mul_pd(_mm256_andnot_pd(sign, t), band), floor);
        sure |= static_cast<unsigned>(_mm256_movemask_pd(
                    _mm256_cmp_pd(_mm256_andnot_pd(sign, _mm256_sub_pd(cut, s)), w, _CMP_GT_OQ)))
                << shift;
      }
      if constexpr (Skip)
        below |= static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(cut, offset, _CMP_LT_OQ)))
                 << shift;
    }
    if constexpr (Skip) skipped[i] = static_cast<row_bits>(below);
    detected[i] = static_cast<row_bits>(det & ~below);
    if (sure != 0xFFU) {
      unsure = ~sure & 0xFFU;
      ++i;
      break;
    }
  }
  _mm256_storeu_pd(lag_sums, lag[0]);
  _mm256_storeu_pd(lag_sums + 4, lag[1]);
  _mm256_storeu_pd(lead_sums, lead[0]);
  _mm256_storeu_pd(lead_sums + 4, lead[1]);
  return i;
}
#endif

/// Decides CUTs i in [0, m) of sum_rows interleaved rows. `q` points at the CUT bin 0 of the
/// interleaved power (bins i - guard - cells - 1 .. i + guard + cells are read); `lag` and
/// `lead` hold each row's half sums for CUT -1 and are advanced. Writes detected[i] (bit r: row
/// r detected) and, with `Skip` (the rule's skip_below_offset), skipped[i] (bit r: row r
/// skipped); without it `skipped` is not touched. `exact(i, r, lag, lead)` decides a cell
/// within the band (its sums are passed). `path::best` runs the AVX-512 variant where the CPU
/// has it (unless `avx512` is false: the tests' way to reach the AVX2 one), else the AVX2
/// variant (docs/performance.md, "SIMD"). With `levels.table` set, the steps' entering lead
/// bins (i + guard + cells, i < m) are made from `levels.bytes` into q (level_source): one per
/// step by the AVX-512 and AVX2 variants, all first by the others; the bins before them are
/// read as q holds them.
template <half_sums Combine, bool Skip, class Exact>
inline void running_sum_rows(
    double* q, std::size_t m, const sum_rows_form& f, std::array<double, sum_rows>& lag,
    std::array<double, sum_rows>& lead, row_bits* detected, row_bits* skipped, Exact&& exact,
    radar_extract::detail::simd::path path = radar_extract::detail::simd::path::best,
    bool avx512 = true, level_source levels = {}) {
  namespace simd = radar_extract::detail::simd;
  constexpr auto rn = static_cast<std::ptrdiff_t>(sum_rows);
  const auto g = static_cast<std::ptrdiff_t>(f.guard);
  const auto n = static_cast<std::ptrdiff_t>(f.cells);
  // offsets (in doubles) of the bins entering and leaving each half, from the CUT's
  const std::ptrdiff_t lag_in = -rn * (g + 1);
  const std::ptrdiff_t lag_out = -rn * (g + n + 1);
  const std::ptrdiff_t lead_in = rn * (g + n);
  const std::ptrdiff_t lead_out = rn * g;
  const double floor =
      reciprocal_band * std::abs(f.offset) + std::numeric_limits<double>::min();  // (subnormals)
  const auto record = [&](std::size_t i, std::size_t r) {
    const auto bit = static_cast<row_bits>(1U << r);
    const cell_state s = exact(i, r, lag[r], lead[r]);
    detected[i] =
        static_cast<row_bits>(s == cell_state::detected ? detected[i] | bit : detected[i] & ~bit);
    if constexpr (Skip)
      skipped[i] =
          static_cast<row_bits>(s == cell_state::skipped ? skipped[i] | bit : skipped[i] & ~bit);
  };

  const auto make_all = [&] {
    if (levels.table != nullptr)
      byte_power(levels.table, levels.bytes + lead_in, 0, sum_rows * m, q + lead_in);
  };
  if (path == simd::path::scalar) {
    make_all();
    for (std::size_t i = 0; i < m; ++i) {
      detected[i] = 0;
      if constexpr (Skip) skipped[i] = 0;
    }
    for (std::size_t r = 0; r < sum_rows; ++r) {
      const double* c = q + r;
      const auto bit = static_cast<row_bits>(1U << r);
      for (std::size_t i = 0; i < m; ++i, c += rn) {
        lag[r] = lag[r] + c[lag_in] - c[lag_out];
        lead[r] = lead[r] + c[lead_in] - c[lead_out];
        const double t = combine_half_sums<Combine>(lag[r], lead[r]) * f.factor;
        const double s = t + f.offset;
        const bool sure = std::abs(*c - s) > std::abs(t) * reciprocal_band + floor;
        bool below = false;
        if constexpr (Skip) below = *c < f.offset;
        if (*c > s && !below) detected[i] = static_cast<row_bits>(detected[i] | bit);
        if constexpr (Skip)
          if (below) skipped[i] = static_cast<row_bits>(skipped[i] | bit);
        if (!sure) record(i, r);
      }
    }
    return;
  }

#if defined(__x86_64__) || defined(__i386__)
  if (path == simd::path::best && simd::cpu_has_avx2_fma()) {
    const sum_offsets offsets{lag_in, lag_out, lead_in, lead_out};
    const std::array<double, 6> constants{f.factor, f.offset, reciprocal_band,
                                          floor,    f.low,    f.high};
    const bool wide = avx512 && simd::cpu_has_avx512f();
    const auto body = [&](auto make, auto bracket, std::size_t i, std::uint64_t& unsure) {
      constexpr bool Make = decltype(make)::value;
      constexpr bool Bracket = decltype(bracket)::value;
      return wide ? running_sum_rows_avx512<Combine, Skip, Make, Bracket>(
                        q, levels, i, m, offsets, constants.data(), lag.data(), lead.data(),
                        detected, skipped, unsure)
                  : running_sum_rows_avx2<Combine, Skip, Make, Bracket>(
                        q, levels, i, m, offsets, constants.data(), lag.data(), lead.data(),
                        detected, skipped, unsure);
    };
    const auto bodies = [&](auto make, std::size_t i, std::uint64_t& unsure) {
      return f.bracket ? body(make, std::true_type{}, i, unsure)
                       : body(make, std::false_type{}, i, unsure);
    };
    for (std::size_t i = 0; i < m;) {
      std::uint64_t unsure = 0;
      i = levels.table != nullptr ? bodies(std::true_type{}, i, unsure)
                                  : bodies(std::false_type{}, i, unsure);
      for (; unsure != 0; unsure &= unsure - 1)
        record(i - 1, static_cast<std::size_t>(std::countr_zero(unsure)));
    }
    return;
  }
#endif
  make_all();
  // One row per lane: batches of 2 doubles on SSE2, 4 on AVX, 8 on AVX-512.
  using batch = std::conditional_t<(simd::lanes<double> <= sum_rows), simd::batch<double>,
                                   simd::batch128<double>>;
  constexpr std::size_t bw = batch::size;
  constexpr std::size_t nv = sum_rows / bw;
  static_assert(sum_rows % bw == 0);
  std::array<batch, nv> vlag;
  std::array<batch, nv> vlead;
  for (std::size_t v = 0; v < nv; ++v) {
    vlag[v] = batch::load_unaligned(lag.data() + v * bw);
    vlead[v] = batch::load_unaligned(lead.data() + v * bw);
  }
  const batch factor(f.factor);
  const batch offset(f.offset);
  const batch band(reciprocal_band);
  const batch vfloor(floor);
  const double* c = q;
  for (std::size_t i = 0; i < m; ++i, c += rn) {
    std::uint64_t det = 0;
    std::uint64_t sure = 0;
    std::uint64_t below = 0;
    for (std::size_t v = 0; v < nv; ++v) {
      const double* cv = c + v * bw;
      vlag[v] = vlag[v] + batch::load_unaligned(cv + lag_in) - batch::load_unaligned(cv + lag_out);
      vlead[v] =
          vlead[v] + batch::load_unaligned(cv + lead_in) - batch::load_unaligned(cv + lead_out);
      const batch t = combine_half_sums<Combine>(vlag[v], vlead[v]) * factor;
      const batch s = t + offset;
      const batch cut = batch::load_unaligned(cv);
      det |= simd::bits(cut > s) << (v * bw);
      sure |= simd::bits(xsimd::abs(cut - s) > xsimd::abs(t) * band + vfloor) << (v * bw);
      if constexpr (Skip) below |= simd::bits(cut < offset) << (v * bw);
    }
    detected[i] = static_cast<row_bits>(det & ~below);
    if constexpr (Skip) skipped[i] = static_cast<row_bits>(below);
    // not sure: NaN lanes too, as in the scalar test
    std::uint64_t unsure = ~sure & ((std::uint64_t{1} << sum_rows) - 1);
    if (unsure != 0) [[unlikely]] {
      for (std::size_t v = 0; v < nv; ++v) {
        vlag[v].store_unaligned(lag.data() + v * bw);
        vlead[v].store_unaligned(lead.data() + v * bw);
      }
      for (; unsure != 0; unsure &= unsure - 1)
        record(i, static_cast<std::size_t>(std::countr_zero(unsure)));
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    vlag[v].store_unaligned(lag.data() + v * bw);
    vlead[v].store_unaligned(lead.data() + v * bw);
  }
}

/// The interleaved copy q[sum_rows * (j - b0) + r] = p[r][j] of bins [b0, b1).
inline void interleave_rows(const std::array<const double*, sum_rows>& p, std::size_t b0,
                            std::size_t b1, double* q) noexcept {
  namespace simd = radar_extract::detail::simd;
  using pair = simd::batch128<double>;
  std::size_t j = b0;
  if constexpr (pair::size == 2 && sum_rows % 2 == 0) {
    // two bins of two rows per zip: (p0[j], p1[j]), (p0[j+1], p1[j+1])
    for (; j + 2 <= b1; j += 2) {
      double* qj = q + sum_rows * (j - b0);
      for (std::size_t r = 0; r < sum_rows; r += 2) {
        const pair a = pair::load_unaligned(p[r] + j);
        const pair b = pair::load_unaligned(p[r + 1] + j);
        xsimd::zip_lo(a, b).store_unaligned(qj + r);
        xsimd::zip_hi(a, b).store_unaligned(qj + sum_rows + r);
      }
    }
  }
  for (; j < b1; ++j)
    for (std::size_t r = 0; r < sum_rows; ++r) q[sum_rows * (j - b0) + r] = p[r][j];
}

/// s[r] += q[sum_rows * k + r] for k in [from, to), in that order: the rows' sums over bins of
/// the interleaved power, side by side.
inline void add_bins(const double* q, std::size_t from, std::size_t to,
                     std::array<double, sum_rows>& s) noexcept {
  for (std::size_t k = from; k < to; ++k)
    for (std::size_t r = 0; r < sum_rows; ++r) s[r] += q[sum_rows * k + r];
}

/// Asks the cache for bytes [b0, b1) of each non-null row: a hint only, no effect on any
/// result.
inline void prefetch_rows(const std::array<const std::uint8_t*, sum_rows>& in, std::size_t b0,
                          std::size_t b1) noexcept {
  for (const std::uint8_t* row : in)
    if (row != nullptr && b1 > b0) radar_extract::detail::simd::prefetch(row + b0, b1 - b0);
}

/// Row r's states from the bits of running_sum_rows: detected (1) from detected[i] bit r,
/// skipped (2) from skipped[i] bit r (none when `skipped` is null); eight cells per step.
inline void states_of_row(const row_bits* detected, const row_bits* skipped, std::size_t m,
                          std::size_t r, cell_state* st) noexcept {
  static_assert(sizeof(cell_state) == 1 && static_cast<int>(cell_state::detected) == 1 &&
                static_cast<int>(cell_state::skipped) == 2);
  constexpr std::uint64_t ones = 0x0101010101010101ULL;
  std::size_t i = 0;
  for (; i + 8 <= m; i += 8) {
    std::uint64_t d = 0;
    std::memcpy(&d, detected + i, 8);
    std::uint64_t out = (d >> r) & ones;
    if (skipped != nullptr) {
      std::uint64_t k = 0;
      std::memcpy(&k, skipped + i, 8);
      out |= ((k >> r) & ones) << 1;
    }
    std::memcpy(st + i, &out, 8);
  }
  for (; i < m; ++i) {
    const unsigned k = skipped != nullptr ? (skipped[i] >> r) & 1U : 0U;
    st[i] = static_cast<cell_state>(((detected[i] >> r) & 1U) | (k << 1));
  }
}

}  // namespace radar_extract::cfar::detail
