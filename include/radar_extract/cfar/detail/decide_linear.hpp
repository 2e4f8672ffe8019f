// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The detector's decide loop for a LinearRule (cfar/concepts.hpp: `S = T*Z + b`),
// eight cells per step with SSE2. Decisions equal the per-cell ones: a cell is detected when
// cut > S with S = scale*z (+ offset), and every near tie (|cut - S| <= tol * max(|cut|, |S|),
// the per-cell test) is handed back to the per-cell path, so the re-decision on the actual cells is
// unchanged. NaN compares false in both (never detected, never a near tie); an infinite CUT or S is
// a near tie in both.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/linear_form.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace radar_extract::cfar::detail {

/// Writes st[i] for cut[i] against z[i], i in [0, n). `tol` is the relative near-tie
/// tolerance; `per_cell(i)` must decide cell i the slow way (it is called for every near tie,
/// after the fast loop wrote its group, and for the tail).
/// With !Offset the rule's offset must be 0 and skip_below_offset false (S = scale*z).
template <bool Offset, class PerCell>
inline void decide_linear(const linear_form& rule, const double* cut, const double* z,
                          std::size_t n, double tol, cell_state* st, PerCell&& per_cell) {
  std::size_t i = 0;
#if defined(__SSE2__)
  // Byte k of states[bits] is bit k of bits (cell k of the group), little-endian.
  static constexpr std::array<std::uint64_t, 256> states = [] {
    std::array<std::uint64_t, 256> t{};
    for (std::uint64_t b = 0; b < 256; ++b)
      for (std::uint64_t k = 0; k < 8; ++k)
        if ((b >> k) & 1U) t[b] |= std::uint64_t{1} << (8 * k);
    return t;
  }();
  const __m128d sign = _mm_set1_pd(-0.0);
  const __m128d k = _mm_set1_pd(rule.scale);
  const __m128d b = _mm_set1_pd(rule.offset);
  const __m128d t = _mm_set1_pd(tol);
  const bool skip = Offset && rule.skip_below_offset;
  (void)b;
  // Bits 2q, 2q+1 of det / near / below for cells at, at+1.
  const auto lanes = [&](std::size_t at, int q, unsigned& det, unsigned& near, unsigned& below) {
    const __m128d c = _mm_loadu_pd(cut + at);
    __m128d s = _mm_mul_pd(k, _mm_loadu_pd(z + at));
    if constexpr (Offset) s = _mm_add_pd(s, b);
    const __m128d ac = _mm_andnot_pd(sign, c);
    const __m128d as = _mm_andnot_pd(sign, s);
    const __m128d d = _mm_andnot_pd(sign, _mm_sub_pd(c, s));
    // max's NaN behaviour differs from std::max's, but d is NaN whenever c or s is
    const __m128d tie = _mm_cmple_pd(d, _mm_mul_pd(t, _mm_max_pd(ac, as)));
    const int shift = 2 * q;
    det |= static_cast<unsigned>(_mm_movemask_pd(_mm_cmpgt_pd(c, s))) << shift;
    near |= static_cast<unsigned>(_mm_movemask_pd(tie)) << shift;
    (void)below;
    if constexpr (Offset)
      below |= static_cast<unsigned>(_mm_movemask_pd(_mm_cmplt_pd(c, b))) << shift;
  };
  for (; i + 8 <= n; i += 8) {
    unsigned det = 0, near = 0, below = 0;
    lanes(i, 0, det, near, below);
    lanes(i + 2, 1, det, near, below);
    lanes(i + 4, 2, det, near, below);
    lanes(i + 6, 3, det, near, below);
    std::uint64_t out = states[det];
    if (skip) out = states[det & ~below] | (states[below] << 1);  // skipped = 2
    std::memcpy(st + i, &out, sizeof out);
    for (; near != 0; near &= near - 1)  // near ties: the per-cell path overwrites
      per_cell(i + static_cast<std::size_t>(std::countr_zero(near)));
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
