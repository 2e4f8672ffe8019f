// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>

#include <radar_extract/cfar/detail/switching_simd.hpp>

namespace radar_extract::cfar::detail {

/// @brief A lower bound of the k-th largest byte of every window of w bytes, for IS-CFAR's
/// pre-screen: out[a] for window starts a in [0, starts) of `b`, with 1 <= k <= w.
/// The first k*s cells (s = w / k) of the window are split into k interleaved combs
/// {a + t + k*u : u < s}; the smallest of the k comb maxima is a byte that at least k
/// distinct cells reach, hence <= the k-th largest. Combs rather than contiguous groups:
/// Oxford rows hold runs of zero bytes between sparse returns, and a run empties a
/// contiguous group but rarely a whole comb (first Oxford scan, F2 preset: 22k half-windows
/// left undecided by combs, 104k by contiguous groups, 20k truly over n_ti).
/// Reads b[0, starts + w - 1); `out`, `t1`, `t2` (scratch) need starts + w - 1 bytes.
inline void is_comb_bound(const std::uint8_t* b, std::size_t starts, std::size_t w, std::size_t k,
                          std::uint8_t* out, std::uint8_t* t1, std::uint8_t* t2) noexcept {
  const std::size_t s = w / k;
  // comb maxima m[i] = max_u b[i + k*u], then the sliding minimum of k of them
  strided_extreme<true>(b, starts + (k - 1), k, s, t2, t1, out);
  strided_extreme<false>(t2, starts, 1, k, out, t1, t2);
}

/// The same lower bound into `low`, and into `high` the largest of the k comb maxima: the
/// largest byte of the window's first k*s cells, a lower bound of the window's largest (IS's
/// byte screen, detail/is_screen.hpp). `t3` is scratch like `t1` and `t2`.
inline void is_comb_bounds(const std::uint8_t* b, std::size_t starts, std::size_t w, std::size_t k,
                           std::uint8_t* low, std::uint8_t* high, std::uint8_t* t1,
                           std::uint8_t* t2, std::uint8_t* t3) noexcept {
  const std::size_t s = w / k;
  strided_extreme<true>(b, starts + (k - 1), k, s, t2, t1, low);
  strided_extreme<true>(t2, starts, 1, k, high, t1, t3);
  strided_extreme<false>(t2, starts, 1, k, low, t1, t2);
}

}  // namespace radar_extract::cfar::detail
