// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>

namespace radar_extract::cfar::detail {

/// Prefix (exclusive, forward) and suffix (backward) sums of `blocks` consecutive full
/// blocks of n values starting at b, walked together: 2 * blocks independent add chains
/// per step, so the adds' latency overlaps (one block alone is latency-bound).
template <std::size_t Blocks, class F>
inline void split_sums_blocks(const double* x, std::size_t b, std::size_t n, double* suf,
                              double* pre, F f) noexcept {
  double rp[Blocks] = {};
  double rs[Blocks] = {};
  for (std::size_t t = 0; t < n; ++t) {
    for (std::size_t k = 0; k < Blocks; ++k) {
      const std::size_t s = b + k * n;
      pre[s + t] = rp[k];
      rp[k] += f(x[s + t]);
      rs[k] += f(x[s + n - 1 - t]);
      suf[s + n - 1 - t] = rs[k];
    }
  }
}

/// @brief Cancellation-free O(1) window sums: the range [lo, hi) is cut into blocks of n;
/// `suf[i]` is the sum of f(x) from i to the end of i's block and `pre[i]` the sum from the
/// start of i's block up to i-1 (0 at a block start). A window of n values starting at a
/// is then `suf[a] + pre[a + n]`: two sums of positive terms of the window itself, never a
/// subtraction (a running sum would keep the residue of a strong value that left). Unlike
/// `block_sums` there is no combine pass; the caller adds the two halves. `suf` needs
/// indices [lo, hi), `pre` [lo, hi]. `f` maps each value first (identity, or x*x for sums
/// of squares).
template <class F>
inline void split_sums(const double* x, std::size_t lo, std::size_t hi, std::size_t n, double* suf,
                       double* pre, F f) noexcept {
  std::size_t b = lo;
  for (; b + 4 * n <= hi; b += 4 * n) split_sums_blocks<4>(x, b, n, suf, pre, f);
  for (; b + n <= hi; b += n) split_sums_blocks<1>(x, b, n, suf, pre, f);
  // the last full block's end starts the next (empty) block: prefix 0
  pre[b] = 0.0;
  if (b < hi) {
    // a partial last block: the window ending at hi needs its whole prefix
    const std::size_t len = hi - b;
    double rp = 0.0;
    double rs = 0.0;
    for (std::size_t t = 0; t < len; ++t) {
      pre[b + t] = rp;
      rp += f(x[b + t]);
      rs += f(x[hi - 1 - t]);
      suf[hi - 1 - t] = rs;
    }
    pre[hi] = rp;
  }
}

}  // namespace radar_extract::cfar::detail
