// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include <radar_extract/cfar/detail/count_below.hpp>
#include <radar_extract/cfar/detail/is_comb_bound.hpp>
#include <radar_extract/cfar/detail/is_level_table.hpp>
#include <radar_extract/cfar/detail/switching_simd.hpp>
#include <radar_extract/cfar/detail/switching_split_sums.hpp>
#include <radar_extract/cfar/interference_switching.hpp>

namespace radar_extract::cfar {

namespace detail {

/// Sum of the x[i] not above limit (`!(x > limit)`), i in [0, n), left to right: the
/// paper's clean cells summed as `interference_switching::estimate` does (same bits).
[[nodiscard]] inline double sum_not_above(const double* x, std::size_t n, double limit) noexcept {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (!(x[i] > limit)) s += x[i];
  return s;
}

}  // namespace detail

inline void interference_switching::estimate_row(const row_context& r, std::span<double> z) const {
  const std::size_t g = r.window.guard;
  const std::size_t w = r.window.cells;
  const auto generic = [&] {
    for (std::size_t j = r.cuts.first; j < r.cuts.last; ++j) {
      const reference_cells c{r.power.subspan(j - g - w, w), r.power.subspan(j + g + 1, w),
                              r.power[j], r.mode};
      z[j - r.cuts.first] = estimate(c);
    }
  };
  if (r.levels.empty() || r.table == nullptr) {
    generic();
    return;
  }
  const bool paper = r.mode == fidelity::paper;
  // Both fidelities switch alike (N_TI = w - I - 1): a half is in the common case when at
  // least k of its cells reach the CUT's level: as coded, not below alpha*CUT (at most
  // n_ti below, k = w - n_ti); in the paper, above alpha*CUT (more than I interferers,
  // k = I + 1). They differ in the level's comparison and in the estimates formed.
  const std::size_t k = paper ? interferers + 1 : (n_ti < w ? w - n_ti : 0);
  if (paper && k > w) {  // (validate rejects I >= w)
    generic();
    return;
  }
  const detail::is_level_table& levels = detail::is_levels(*r.table, alpha, paper);
  const std::uint8_t* b = r.levels.data();
  const double* p = r.power.data();
  const std::size_t count = r.cuts.size();
  const std::size_t first = r.cuts.first;
  const std::size_t lo = first - g - w;  // first bin any window touches
  const std::size_t hi = r.cuts.last + g + w;
  const std::size_t starts = hi - w + 1 - lo;  // window starts lo .. hi-w

  // Per-thread scratch, grown to the longest row and reused (no allocation per azimuth).
  thread_local std::vector<double> sums;
  thread_local std::vector<std::uint8_t> bytes;
  const std::size_t size = r.power.size() + 1;
  if (sums.size() < 2 * size) sums.resize(2 * size);
  if (bytes.size() < 4 * size + 8) bytes.resize(4 * size + 8);  // + 8: whole words of `ok`
  double* const suf = sums.data();
  double* const pre = suf + size;
  std::uint8_t* const bound = bytes.data();
  std::uint8_t* const t1 = bound + size;
  std::uint8_t* const t2 = t1 + size;
  std::uint8_t* const ok = t2 + size;

  // Window sums of the power, cancellation-free: window at a = suf[a] + pre[a + w].
  detail::split_sums(p, lo, hi, w, suf, pre, [](double x) { return x; });
  const double* const sl = suf + (first - g - w);
  const double* const pl = pre + first - g;
  const double* const sr = suf + (first + g + 1);
  const double* const pr = pre + (first + g + 1 + w);
  // Every CUT first gets the level of the common case (as coded: neither side has more than
  // n_ti cells below; paper: both sides have more than I interferers, Z of all cells, as a
  // mean or with the code's precedence); the pre-screen below finds the CUTs that may be
  // otherwise.
  const double half_scale = 1.0 / (2.0 * static_cast<double>(w));
  if (paper && literal) {
    detail::mean_of_two_windows(sl, pl, sr, pr, half_scale, z.data(), count);
  } else {
    detail::lag_plus_scaled_lead(sl, pl, sr, pr, half_scale, z.data(), count);
  }
  if (k == 0) return;  // as coded, n_ti >= w: a half never holds more, always that case

  // The common case of a half is "at least k of its bytes >= below[c]": true whenever a
  // lower bound of the k-th largest byte of the half is >= below[c] (see is_comb_bound).
  detail::is_comb_bound(b + lo, starts, w, k, bound + lo, t1 + lo, t2 + lo);
  bool all = false;
  if (levels.affine) {
    all = detail::both_at_least(bound + (first - g - w), bound + (first + g + 1), b + first,
                                levels.shift, ok, count);
  } else {
    all = true;
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t level = levels.below[b[first + i]];
      const bool fine = bound[first - g - w + i] >= level && bound[first + g + 1 + i] >= level;
      ok[i] = fine ? 0 : 1;
      all = all && fine;
    }
  }
  if (all) return;

  // The few CUTs the bound does not clear (strong CUTs, edges): exact counts. Found eight
  // flags at a time; the work per CUT is branch-light (its cases are data-dependent).
  const double inv_w = 1.0 / static_cast<double>(w);
  std::fill(ok + count, ok + count + 8, std::uint8_t{0});  // whole words: a fixed-size load
  for (std::size_t i0 = 0; i0 < count; i0 += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, ok + i0, 8);
    while (word != 0) {
      const std::size_t i = i0 + static_cast<std::size_t>(std::countr_zero(word)) / 8;
      word &= ~(std::uint64_t{0xFF} << (8 * (i - i0)));
      const std::size_t j = first + i;
      const std::size_t level = levels.below[b[j]];
      // a half whose bound holds is in the common case: not counted. na, nb: the cells
      // below `level` (as coded: below alpha*CUT; paper: the clean cells, not above it)
      const std::size_t na =
          bound[j - g - w] >= level ? 0 : detail::count_below(b + (j - g - w), w, level);
      const std::size_t nb =
          bound[j + g + 1] >= level ? 0 : detail::count_below(b + (j + g + 1), w, level);
      const bool rare_lag = w - na < k;
      const bool rare_lead = w - nb < k;
      if (rare_lag && rare_lead) {
        const double thr = alpha * p[j];
        if (paper) {
          // at most I interferers per half: Z of the clean cells, in the plain order
          const double clean_lag = detail::sum_not_above(p + (j - g - w), w, thr);
          const double clean_lead = detail::sum_not_above(p + (j + g + 1), w, thr);
          const auto n_clean = static_cast<double>(na + nb);
          z[i] = literal ? (clean_lag + clean_lead) / n_clean : clean_lag + clean_lead / n_clean;
        } else {
          // the cells below alpha*CUT (exactly the bytes below `level`), as coded
          z[i] = detail::sum_below(p + (j - g - w), w, thr) +
                 detail::sum_below(p + (j + g + 1), w, thr) / static_cast<double>(na + nb);
        }
      } else if (rare_lag != rare_lead) {
        // as coded, many cells below on one side; paper, few interferers on one side: the
        // mean of the other half
        z[i] = (rare_lead ? sl[i] + pl[i] : sr[i] + pr[i]) * inv_w;
      }
    }
  }
}

}  // namespace radar_extract::cfar
