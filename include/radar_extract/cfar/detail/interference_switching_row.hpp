// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include <radar_extract/cfar/concepts.hpp>
#include <radar_extract/cfar/detail/count_below.hpp>
#include <radar_extract/cfar/detail/is_comb_bound.hpp>
#include <radar_extract/cfar/detail/is_level_table.hpp>
#include <radar_extract/cfar/detail/is_screen.hpp>
#include <radar_extract/cfar/detail/switching_simd.hpp>
#include <radar_extract/cfar/detail/switching_split_sums.hpp>
#include <radar_extract/cfar/interference_switching.hpp>
#include <radar_extract/cfar/linear_form.hpp>

namespace radar_extract::cfar {

template <class HalfSum>
inline double interference_switching::switched_z(const row_context& r, std::size_t j,
                                                 std::size_t level, bool lag_common,
                                                 bool lead_common, HalfSum&& half_sum) const {
  const std::size_t g = r.window.guard;
  const std::size_t w = r.window.cells;
  const bool paper = r.mode == fidelity::paper;
  const std::size_t k = common_count(r);
  const std::uint8_t* b = r.levels.data();
  const double* p = r.power.data();
  // na, nb: the cells below `level` (as coded: below alpha*CUT; paper: the clean cells, not
  // above it); a half whose bound holds is in the common case, not counted
  const std::size_t na = lag_common ? 0 : detail::count_below(b + (j - g - w), w, level);
  const std::size_t nb = lead_common ? 0 : detail::count_below(b + (j + g + 1), w, level);
  const bool rare_lag = w - na < k;
  const bool rare_lead = w - nb < k;
  const double half_scale = 1.0 / (2.0 * static_cast<double>(w));
  const std::size_t lag = j - g - w;
  const std::size_t lead = j + g + 1;
  if (!rare_lag && !rare_lead) {
    const double sl = half_sum(lag);
    const double sr = half_sum(lead);
    return paper && literal ? (sl + sr) * half_scale : sl + sr * half_scale;
  }
  if (rare_lag != rare_lead) {
    // as coded, many cells below on one side; paper, few interferers on one side: the mean
    // of the other half
    return half_sum(rare_lead ? lag : lead) / static_cast<double>(w);
  }
  const double thr = alpha * p[j];
  if (paper) {
    // at most I interferers per half: Z of the clean cells
    const double clean_lag = detail::sum_below<true>(p + (j - g - w), w, thr);
    const double clean_lead = detail::sum_below<true>(p + (j + g + 1), w, thr);
    const auto n_clean = static_cast<double>(na + nb);
    return literal ? (clean_lag + clean_lead) / n_clean : clean_lag + clean_lead / n_clean;
  }
  // the cells below alpha*CUT (exactly the bytes below `level`), as coded
  return detail::sum_below(p + (j - g - w), w, thr) +
         detail::sum_below(p + (j + g + 1), w, thr) / static_cast<double>(na + nb);
}

inline std::size_t interference_switching::common_count(const row_context& r) const noexcept {
  const std::size_t w = r.window.cells;
  // Both fidelities switch alike (N_TI = w - I - 1): a half is in the common case when at
  // least k of its cells reach the CUT's level: as coded, not below alpha*CUT (at most
  // n_ti below, k = w - n_ti); in the paper, above alpha*CUT (more than I interferers,
  // k = I + 1). 0: every half is common (as coded, n_ti >= w); > w: none can be.
  if (r.mode == fidelity::paper) return interferers + 1;
  return n_ti < w ? w - n_ti : 0;
}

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
  const std::size_t k = common_count(r);
  const bool paper = r.mode == fidelity::paper;
  if (r.levels.empty() || r.table == nullptr || k > w) {  // (validate rejects I >= w)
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
  std::fill(ok + count, ok + count + 8, std::uint8_t{0});  // whole words: a fixed-size load
  for (std::size_t i0 = 0; i0 < count; i0 += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, ok + i0, 8);
    while (word != 0) {
      const std::size_t i = i0 + static_cast<std::size_t>(std::countr_zero(word)) / 8;
      word &= ~(std::uint64_t{0xFF} << (8 * (i - i0)));
      const std::size_t j = first + i;
      const std::size_t level = levels.below[b[j]];
      z[i] = switched_z(r, j, level, bound[j - g - w] >= level, bound[j + g + 1] >= level,
                        [&](std::size_t a) { return suf[a] + pre[a + w]; });
    }
  }
}

template <class Rule, class Decide>
inline bool interference_switching::decide_row(const row_context& r, const Rule& rule,
                                               std::span<cell_state> states,
                                               Decide&& decide) const {
  if constexpr (LinearRule<Rule>) {
    const linear_form f = rule.linear();
    const std::size_t g = r.window.guard;
    const std::size_t w = r.window.cells;
    const std::size_t k = common_count(r);
    const std::size_t count = r.cuts.size();
    // S = T*Z with T >= 0 only: a CUT the screen settles is clear
    if (f.offset != 0.0 || f.skip_below_offset || r.levels.empty() || r.table == nullptr ||
        k == 0 || k > w || count == 0)
      return false;
    const bool paper = r.mode == fidelity::paper;
    const detail::is_screen_table& screen =
        detail::is_screen(*r.table, f.scale, w, paper && literal);
    if (!screen.usable) return false;
    const detail::is_level_table& levels = detail::is_levels(*r.table, alpha, paper);
    const std::uint8_t* b = r.levels.data();
    const double* p = r.power.data();
    const std::size_t first = r.cuts.first;
    const std::size_t lo = first - g - w;  // first bin any window touches
    const std::size_t hi = r.cuts.last + g + w;
    const std::size_t starts = hi - w + 1 - lo;  // window starts lo .. hi-w
    const std::size_t size = r.power.size() + 1;
    const detail::screen_scratch scratch = detail::screen_scratch_for(size, 5);
    std::uint64_t* const need = scratch.need;
    std::uint8_t* const low = scratch.bytes;
    std::uint8_t* const high = low + size;
    std::uint8_t* const t1 = high + size;
    std::uint8_t* const t2 = t1 + size;
    std::uint8_t* const t3 = t2 + size;

    // per half: a lower bound of its k-th largest byte (common when it reaches the level) and
    // of its largest (the screen)
    detail::is_comb_bounds(b + lo, starts, w, k, low + lo, high + lo, t1 + lo, t2 + lo, t3 + lo);
    const detail::is_screen_input in{.cut = b + first,
                                     .below = levels.below.data(),
                                     .low_lag = low + (first - g - w),
                                     .low_lead = low + (first + g + 1),
                                     .high_lag = high + (first - g - w),
                                     .high_lead = high + (first + g + 1),
                                     .count = count,
                                     .affine = levels.affine,
                                     .shift = levels.shift};
    std::fill(states.begin(), states.end(), cell_state::clear);
    if (!detail::is_screen_flags(in, screen, need)) return true;

    // The CUTs the screen leaves (detections, strong CUTs, edges): exact counts and sums,
    // then the detector's decision (near ties re-decided on the cells)
    for (std::size_t i0 = 0; i0 < count; i0 += 64) {
      for (std::uint64_t word = need[i0 / 64]; word != 0; word &= word - 1) {
        const std::size_t i = i0 + static_cast<std::size_t>(std::countr_zero(word));
        const std::size_t j = first + i;
        const std::size_t level = levels.below[b[j]];
        decide(i, switched_z(r, j, level, low[j - g - w] >= level, low[j + g + 1] >= level,
                             [&](std::size_t a) { return detail::window_sum(p + a, w); }));
      }
    }
    return true;
  } else {
    return false;
  }
}

}  // namespace radar_extract::cfar
