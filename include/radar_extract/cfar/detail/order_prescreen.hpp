// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <radar_extract/cfar/affine_threshold.hpp>
#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/scaled_threshold.hpp>

namespace radar_extract::cfar::detail {

/// True for bound threshold rules whose decision, for a fixed CUT, changes at most once as
/// Z grows (S is a monotone function of Z, compared with the CUT): if `decide(cut, z1)` and
/// `decide(cut, z3)` agree, every z2 between gets the same state. The OS/TM pre-screen
/// relies on it; other rules always take the exact path.
template <class Rule>
inline constexpr bool monotone_rule = false;
template <>
inline constexpr bool monotone_rule<scaled_threshold::bound> = true;
template <>
inline constexpr bool monotone_rule<affine_threshold::bound> = true;

/// @brief Early decisions for the ranked (OS/TM) fast path on 8-bit scans. For a CUT of
/// level b: when the lowest rank of the estimate is known to lie at a level >= `from[b]`
/// (a lower bound the rank cursor keeps almost for free), the cell's state is `state[b]`
/// whatever the exact Z, so neither the exact rank nor the trimmed sum is needed.
/// `from[b] == 256` means "never decide early".
struct order_prescreen {
  std::array<std::uint16_t, 256> from{};         ///< smallest sufficient lower-bound level
  std::array<cell_state, 256> state{};           ///< the decision it implies
  bool uniform = false;                          ///< every early decision is `uniform_state`
  cell_state uniform_state = cell_state::clear;  ///< (when `uniform`)
};

/// Builds the pre-screen for a monotone `rule` and level powers `v` (non-decreasing), for a
/// clutter estimate that is the mean of `terms` values at levels in [c, 255].
/// With `terms == 1` (OS) Z is exactly a table value. Otherwise (TM) the computed mean of
/// values in [v[lo], v[hi]], in any summation order, lies within a relative
/// `(terms + 2) * 2^-52` of that interval (non-negative terms), so each level's interval is
/// widened by it; a table with negative values gets no early decisions for TM.
template <class Rule>
[[nodiscard]] order_prescreen make_order_prescreen(const Rule& rule,
                                                   const std::array<double, 256>& v,
                                                   std::size_t terms) {
  order_prescreen p;
  double rel = 0.0;
  if (terms > 1) {
    rel = static_cast<double>(terms + 2) * 0x1p-52;
    if (!(v[0] >= 0.0) || !std::isfinite(v[255]) || !(rel < 1e-3)) {
      p.from.fill(256);
      p.state.fill(cell_state::clear);
      return p;
    }
  }
  const auto lower = [&](std::size_t c) { return v[c] * (1.0 - rel); };
  const double top = v[255] * (1.0 + rel);
  for (std::size_t b = 0; b < 256; ++b) {
    const double cut = v[b];
    const cell_state s = rule.decide(cut, top);
    p.state[b] = s;
    if (rule.decide(cut, lower(255)) != s) {
      p.from[b] = 256;
      continue;
    }
    // smallest c whose lower end already gives s (a monotone predicate in c)
    std::size_t lo = 0;
    std::size_t hi = 255;
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (rule.decide(cut, lower(mid)) == s) {
        hi = mid;
      } else {
        lo = mid + 1;
      }
    }
    p.from[b] = static_cast<std::uint16_t>(lo);
  }
  bool seen = false;
  p.uniform = true;
  for (std::size_t b = 0; b < 256; ++b) {
    if (p.from[b] > 255) continue;
    if (!seen) p.uniform_state = p.state[b];
    seen = true;
    p.uniform = p.uniform && p.state[b] == p.uniform_state;
  }
  return p;
}

}  // namespace radar_extract::cfar::detail
