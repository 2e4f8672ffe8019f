// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace radar_extract::cfar::detail {

/// @brief IS-CFAR's comparison `P < alpha * P_cut` on an 8-bit scan as byte levels: a cell
/// of byte x is below the CUT of byte c exactly when x < below[c] (the table is monotone,
/// so the levels below are a prefix). Built with the same double arithmetic as the
/// reference (`v[x] < alpha * v[c]`). `inclusive` tables count `v[x] <= alpha * v[c]`
/// instead: the paper's clean cells, those not above alpha*CUT (`!(P > alpha * P_cut)`). When
/// below[c] = max(c - shift, 0) for every c (the square law: alpha = 0.003 is 25.2 dB, shift 25),
/// the test vectorises as a saturating byte subtraction.
struct is_level_table {
  std::array<std::uint16_t, 256> below{};  ///< number of levels x with v[x] < alpha * v[c]
  bool affine = false;                     ///< below[c] == max(c - shift, 0) for all c
  std::uint8_t shift = 0;
  const std::array<double, 256>* table = nullptr;  ///< what it was built from
  double alpha = 0.0;
  bool inclusive = false;  ///< levels with v[x] <= alpha * v[c] (paper) rather than <
};

/// Builds the table for byte -> power table v (non-decreasing) and alpha.
[[nodiscard]] inline is_level_table make_is_levels(const std::array<double, 256>& v, double alpha,
                                                   bool inclusive = false) noexcept {
  is_level_table t;
  t.table = &v;
  t.alpha = alpha;
  t.inclusive = inclusive;
  for (std::size_t c = 0; c < 256; ++c) {
    const double x = alpha * v[c];
    std::size_t n = 0;
    while (n < 256 && (inclusive ? v[n] <= x : v[n] < x)) ++n;
    t.below[c] = static_cast<std::uint16_t>(n);
  }
  const std::size_t d = 255 - t.below[255];
  t.affine = t.below[255] > 0;
  for (std::size_t c = 0; c < 256 && t.affine; ++c) {
    const std::size_t expect = c > d ? c - d : 0;
    t.affine = t.below[c] == expect;
  }
  t.shift = static_cast<std::uint8_t>(t.affine ? d : 0);
  return t;
}

/// The level table for (v, alpha, inclusive), rebuilt only when one changes (per thread;
/// one entry per kind, so alternating fidelities do not rebuild).
[[nodiscard]] inline const is_level_table& is_levels(const std::array<double, 256>& v, double alpha,
                                                     bool inclusive = false) noexcept {
  thread_local std::array<is_level_table, 2> cached;
  is_level_table& t = cached[inclusive ? 1 : 0];
  if (t.table != &v || !(t.alpha == alpha)) t = make_is_levels(v, alpha, inclusive);
  return t;
}

}  // namespace radar_extract::cfar::detail
