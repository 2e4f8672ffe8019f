// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include <radar_extract/cfar/detail/switching_simd.hpp>
#include <radar_extract/cfar/variability_index.hpp>

namespace radar_extract::cfar {

inline void variability_index::estimate_row(const row_context& r, std::span<double> z) const {
  const std::size_t g = r.window.guard;
  const std::size_t w = r.window.cells;
  const std::size_t first = r.cuts.first;
  const std::size_t count = r.cuts.size();
  const std::size_t lo = first - g - w;  // first bin any window touches
  const std::size_t hi = r.cuts.last + g + w;
  // Per-thread scratch, grown to the longest row and reused (no allocation per azimuth).
  thread_local std::vector<double> scratch;
  thread_local std::vector<std::uint8_t> flags;
  const std::size_t size = r.power.size() + 1;
  if (scratch.size() < 6 * size) scratch.resize(6 * size);
  if (flags.size() < 2 * size) flags.resize(2 * size);
  double* const suf = scratch.data();    // pairs
  double* const pairs = suf + 2 * size;  // pairs
  double* const sum = pairs + 2 * size;
  double* const var = sum + size;
  std::uint8_t* const window_tie = flags.data();
  std::uint8_t* const tie = window_tie + size;
  const double* const p = r.power.data();
  detail::window_sum_pairs(p, lo, hi, w, suf, pairs);

  const double wd = static_cast<double>(w);
  const bool as_coded = r.mode == fidelity::as_coded;
  // The tests are trusted when clear of their tie by 1e-12 (relative): the block sums and
  // the reference's plain sums differ by ~1e-14.
  const detail::vi_switch sw{as_coded ? 2.0 * wd : wd, k_vi,    k_mr, 1.0 / wd,
                             1.0 / (2.0 * wd),         as_coded};
  const std::size_t starts = hi - w + 1 - lo;  // window starts lo .. hi-w
  bool positive = true;
  const bool window_ties =
      sw.windows(pairs + 2 * lo, starts, sum + lo, var + lo, window_tie + lo, positive);
  if (!positive) {  // a window sum <= 0 (identity or log law on odd samples): per cell
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t j = first + i;
      const reference_cells c{r.power.subspan(j - g - w, w), r.power.subspan(j + g + 1, w), p[j],
                              r.mode};
      z[i] = estimate(c);
    }
    return;
  }
  const std::size_t a1 = first - g - w;  // lag window start of the first CUT
  const std::size_t a2 = first + g + 1;  // its lead window start
  std::fill(tie, tie + count, std::uint8_t{0});
  const bool ratio_ties = sw.levels(sum + a1, var + a1, sum + a2, var + a2, count, z.data(), tie);
  if (!window_ties && !ratio_ties) return;
  for (std::size_t i = 0; i < count; ++i) {
    if (tie[i] == 0 && window_tie[a1 + i] == 0 && window_tie[a2 + i] == 0) continue;
    const std::size_t j = first + i;
    const reference_cells c{r.power.subspan(j - g - w, w), r.power.subspan(j + g + 1, w), p[j],
                            r.mode};
    z[i] = estimate(c);
  }
}

}  // namespace radar_extract::cfar
