// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The detector's decide loop for the linear rules (`scaled_threshold`, `affine_threshold`),
// four cells per step with SSE2. Decisions equal the per-cell ones: a cell is detected when
// cut > S with S = scale*z (+ offset), and every four-cell group holding a near tie
// (|cut - S| <= tol * max(|cut|, |S|), the per-cell test) is handed back whole to the
// per-cell path, so the re-decision on the actual cells is unchanged. NaN compares false
// in both (never detected, never a near tie); an infinite CUT or S is a near tie in both.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <radar_extract/cfar/cell_state.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace radar_extract::cfar::detail {

/// A linear threshold rule S = scale*z + offset (offset 0 and unused when !Offset); with
/// `skip_below_offset` a CUT below the offset is `skipped` (it takes precedence).
struct linear_rule {
  double scale = 1.0;
  double offset = 0.0;
  bool skip_below_offset = false;
};

/// Writes st[i] for cut[i] against z[i], i in [0, n). `tol` is the relative near-tie
/// tolerance; `per_cell(i)` must decide cell i the slow way (it is called for every cell of a
/// group with a near tie, and for the tail).
template <bool Offset, class PerCell>
inline void decide_linear(const linear_rule& rule, const double* cut, const double* z,
                          std::size_t n, double tol, cell_state* st, PerCell&& per_cell) {
  std::size_t i = 0;
#if defined(__SSE2__)
  // Byte k of states[bits] is bit k of bits (cell k of the group), little-endian.
  static constexpr std::array<std::uint32_t, 16> states = [] {
    std::array<std::uint32_t, 16> t{};
    for (std::uint32_t b = 0; b < 16; ++b)
      for (std::uint32_t k = 0; k < 4; ++k)
        if ((b >> k) & 1U) t[b] |= 1U << (8 * k);
    return t;
  }();
  const __m128d sign = _mm_set1_pd(-0.0);
  const __m128d k = _mm_set1_pd(rule.scale);
  const __m128d b = _mm_set1_pd(rule.offset);
  const __m128d t = _mm_set1_pd(tol);
  const bool skip = Offset && rule.skip_below_offset;
  const auto lanes = [&](std::size_t at, int& det, int& near, int& below) {
    const __m128d c = _mm_loadu_pd(cut + at);
    __m128d s = _mm_mul_pd(k, _mm_loadu_pd(z + at));
    if constexpr (Offset) s = _mm_add_pd(s, b);
    const __m128d ac = _mm_andnot_pd(sign, c);
    const __m128d as = _mm_andnot_pd(sign, s);
    const __m128d d = _mm_andnot_pd(sign, _mm_sub_pd(c, s));
    // max's NaN behaviour differs from std::max's, but d is NaN whenever c or s is
    const __m128d tie = _mm_cmple_pd(d, _mm_mul_pd(t, _mm_max_pd(ac, as)));
    det = _mm_movemask_pd(_mm_cmpgt_pd(c, s));
    near = _mm_movemask_pd(tie);
    below = Offset ? _mm_movemask_pd(_mm_cmplt_pd(c, b)) : 0;
  };
  for (; i + 4 <= n; i += 4) {
    int d0 = 0, n0 = 0, b0 = 0, d1 = 0, n1 = 0, b1 = 0;
    lanes(i, d0, n0, b0);
    lanes(i + 2, d1, n1, b1);
    if ((n0 | n1) != 0) {
      for (std::size_t m = i; m < i + 4; ++m) per_cell(m);
      continue;
    }
    const auto det = static_cast<std::uint32_t>(d0 | (d1 << 2));
    std::uint32_t out = states[det];
    if (skip) {
      const auto below = static_cast<std::uint32_t>(b0 | (b1 << 2));
      out = states[det & ~below] | (states[below] << 1);  // skipped = 2
    }
    std::memcpy(st + i, &out, sizeof out);
  }
#else
  (void)rule;
  (void)cut;
  (void)z;
  (void)tol;
  (void)st;
#endif
  for (; i < n; ++i) per_cell(i);
}

}  // namespace radar_extract::cfar::detail
