// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The detector's decide loop for a LinearRule (cfar/concepts.hpp: `S = T*Z + b`),
// eight cells per step over the toolkit's batches (detail/simd/). Decisions equal the per-cell
// ones: a cell is detected when cut > S with S = scale*z (+ offset), and every near tie (|cut - S|
// <= tol * max(|cut|, |S|), the per-cell test) is handed back to the per-cell path, so the
// re-decision on the actual cells is unchanged. NaN compares false in both (never detected, never a
// near tie); an infinite CUT or S is a near tie in both.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/linear_form.hpp>
#include <radar_extract/detail/simd/batch.hpp>
#include <radar_extract/detail/simd/bits.hpp>

namespace radar_extract::cfar::detail {

/// Writes st[i] for cut[i] against z[i], i in [0, n). `tol` is the relative near-tie
/// tolerance; `per_cell(i)` must decide cell i the slow way (it is called for every near tie,
/// after the fast loop wrote its group, and for the tail).
/// With !Offset the rule's offset must be 0 and skip_below_offset false (S = scale*z).
template <bool Offset, class PerCell>
inline void decide_linear(const linear_form& rule, const double* cut, const double* z,
                          std::size_t n, double tol, cell_state* st, PerCell&& per_cell) {
  namespace simd = radar_extract::detail::simd;
  using batch = simd::batch<double>;
  constexpr std::size_t bw = batch::size;
  constexpr std::size_t group = 8;  // cells per step: one byte of bits -> eight states
  static_assert(group % bw == 0);
  // Byte k of states[bits] is bit k of bits (cell k of the group), little-endian.
  static constexpr std::array<std::uint64_t, 256> states = [] {
    std::array<std::uint64_t, 256> t{};
    for (std::uint64_t b = 0; b < 256; ++b)
      for (std::uint64_t k = 0; k < 8; ++k)
        if ((b >> k) & 1U) t[b] |= std::uint64_t{1} << (8 * k);
    return t;
  }();
  const batch k(rule.scale);
  const batch b(rule.offset);
  const batch t(tol);
  const bool skip = Offset && rule.skip_below_offset;
  std::size_t i = 0;
  for (; i + group <= n; i += group) {
    std::uint64_t det = 0;
    std::uint64_t near = 0;
    std::uint64_t below = 0;
    for (std::size_t q = 0; q < group; q += bw) {
      const batch c = batch::load_unaligned(cut + i + q);
      batch s = k * batch::load_unaligned(z + i + q);
      if constexpr (Offset) s = s + b;
      // max's NaN behaviour differs from std::max's, but the difference is NaN whenever c or
      // s is, and NaN is never a near tie
      const auto tie = xsimd::abs(c - s) <= t * xsimd::max(xsimd::abs(c), xsimd::abs(s));
      det |= simd::bits(c > s) << q;
      near |= simd::bits(tie) << q;
      if constexpr (Offset) below |= simd::bits(c < b) << q;
    }
    std::uint64_t out = states[det];
    if (skip) out = states[det & ~below] | (states[below] << 1);  // skipped = 2
    std::memcpy(st + i, &out, sizeof out);
    for (; near != 0; near &= near - 1)  // near ties: the per-cell path overwrites
      per_cell(i + static_cast<std::size_t>(std::countr_zero(near)));
  }
  for (; i < n; ++i) per_cell(i);
}

}  // namespace radar_extract::cfar::detail
