// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include <radar_extract/cfar/concepts.hpp>
#include <radar_extract/cfar/detail/is_screen.hpp>
#include <radar_extract/cfar/detail/switching_simd.hpp>
#include <radar_extract/cfar/detail/switching_split_sums.hpp>
#include <radar_extract/cfar/detail/vi_screen.hpp>
#include <radar_extract/cfar/variability_index.hpp>

namespace radar_extract::cfar {

inline double variability_index::estimate_at(const row_context& r, std::size_t j) const {
  const std::size_t g = r.window.guard;
  const std::size_t w = r.window.cells;
  return estimate(
      {r.power.subspan(j - g - w, w), r.power.subspan(j + g + 1, w), r.power[j], r.mode});
}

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
      z[i] = estimate_at(r, j);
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
    z[i] = estimate_at(r, j);
  }
}

template <bool StoreBound, class Rule, class Out>
inline bool variability_index::screen_row(const row_context& r, const Rule& rule,
                                          std::span<double> z, Out&& out) const {
  const linear_form f = rule.linear();
  const std::size_t g = r.window.guard;
  const std::size_t w = r.window.cells;
  const std::size_t first = r.cuts.first;
  const std::size_t count = r.cuts.size();
  const std::size_t lo = first - g - w;  // first bin any window touches
  const std::size_t hi = r.cuts.last + g + w;
  const double* const p = r.power.data();
  if (count == 0 || !(f.scale >= 0.0)) return false;
  // The bound needs non-negative values (sums without cancellation, within their rounding
  // bound of the references' sums) and a threshold that does not decrease with Z.
  const detail::value_range v = r.table != nullptr && !r.levels.empty()
                                    ? detail::range_of(r.table->data(), r.table->size())
                                    : detail::range_of(p + lo, hi - lo);
  if (!v.ok || !(v.min >= 0.0)) return false;
  thread_local std::vector<double> scratch;
  thread_local std::vector<std::uint8_t> flags;
  thread_local std::vector<std::uint64_t> need;
  const std::size_t size = r.power.size() + 1;
  if (scratch.size() < 4 * size) scratch.resize(4 * size);
  if (flags.size() < size) flags.resize(size);
  if (need.size() < size / 64 + 1) need.resize(size / 64 + 1);
  double* const suf = scratch.data();
  double* const pre = suf + size;
  double* const suf_sq = pre + size;
  double* const pre_sq = suf_sq + size;

  detail::split_sums(p, lo, hi, w, suf, pre, [](double x) { return x; });
  const std::size_t a1 = first - g - w;  // lag window start of the first CUT
  const std::size_t a2 = first + g + 1;  // its lead window start
  const double wd = static_cast<double>(w);
  const double bound_scale = (1.0 - detail::vi_screen_margin(w)) / wd;
  // 2w times the largest value finite: no window sum can overflow, no check per CUT
  const bool finite = v.max <= std::numeric_limits<double>::max() / (2.0 * wd + 2.0);
  const auto screen = [&](auto with_offset, auto check) {
    const detail::vi_screen_input in{.lag_suffix = suf + a1,
                                     .lag_prefix = pre + a1 + w,
                                     .lead_suffix = suf + a2,
                                     .lead_prefix = pre + a2 + w,
                                     .cut = p + first,
                                     .count = count,
                                     .bound_scale = bound_scale,
                                     .scale = f.scale,
                                     .offset = f.offset};
    return detail::vi_screen<decltype(with_offset)::value, decltype(check)::value, StoreBound>(
        in, z.data(), need.data());
  };
  // (S = T*Z + 0 is S = T*Z: a zero offset takes the kernel without the add)
  const auto screen_sums = [&](auto with_offset) {
    return finite ? screen(with_offset, std::false_type{}) : screen(with_offset, std::true_type{});
  };
  const bool any_left =
      f.offset != 0.0 ? screen_sums(std::true_type{}) : screen_sums(std::false_type{});
  if (!any_left) return true;  // the bound settled every CUT

  // The CUTs the bound does not settle: sums of squares of their windows, the switch with
  // its near-tie checks (a near tie, or a sum not > 0 or not finite: per-cell estimate).
  const bool as_coded = r.mode == fidelity::as_coded;
  const detail::vi_switch sw{as_coded ? 2.0 * wd : wd, k_vi,    k_mr, 1.0 / wd,
                             1.0 / (2.0 * wd),         as_coded};
  detail::lazy_square_sums sq(p, lo, hi, w, suf_sq, pre_sq, flags.data());
  for (std::size_t i0 = 0; i0 < count; i0 += 64) {
    for (std::uint64_t word = need[i0 / 64]; word != 0; word &= word - 1) {
      const std::size_t i = i0 + static_cast<std::size_t>(std::countr_zero(word));
      out(i,
          switched_z(r, sw, first + i, suf[a1 + i] + pre[a1 + i + w], suf[a2 + i] + pre[a2 + i + w],
                     [&](std::size_t a) { return sq.window(a); }));
    }
  }
  return true;
}

template <class Squares>
inline double variability_index::switched_z(const row_context& r, const detail::vi_switch& sw,
                                            std::size_t j, double sl, double sr,
                                            Squares&& squares) const {
  const std::size_t g = r.window.guard;
  const std::size_t w = r.window.cells;
  bool tie = !(sl > 0.0 && sr > 0.0 && sl <= std::numeric_limits<double>::max() &&
               sr <= std::numeric_limits<double>::max());
  double zi = 0.0;
  if (!tie) {
    bool tie_lag = false;
    bool tie_lead = false;
    bool tie_mr = false;
    const bool var_lag = sw.variable(sl, squares(j - g - w), tie_lag);
    const bool var_lead = sw.variable(sr, squares(j + g + 1), tie_lead);
    zi = sw.level(sl, var_lag, sr, var_lead, tie_mr);
    tie = tie_lag || tie_lead || tie_mr;
  }
  return tie ? estimate_at(r, j) : zi;
}

template <class Decide>
inline bool variability_index::byte_screen_row(const row_context& r, const linear_form& f,
                                               Decide&& decide) const {
  const std::size_t g = r.window.guard;
  const std::size_t w = r.window.cells;
  const std::size_t first = r.cuts.first;
  const std::size_t count = r.cuts.size();
  if (r.levels.empty() || r.table == nullptr || count == 0) return false;
  // Z >= min(lag, lead) / w >= v[m] / w for m the smaller of the halves' largest bytes (a
  // sum of non-negative powers is never below one of them): IS's `lag` reach form is
  // exactly T * fl(v[m] / w)
  const detail::is_screen_table& screen = detail::is_screen(*r.table, f.scale, w, false);
  if (!screen.usable) return false;
  const std::size_t lo = first - g - w;  // first bin any window touches
  const std::size_t hi = r.cuts.last + g + w;
  const std::size_t starts = hi - w + 1 - lo;  // window starts lo .. hi-w
  const std::uint8_t* const b = r.levels.data();
  const double* const p = r.power.data();
  const std::size_t size = r.power.size() + 1;
  const detail::screen_scratch scratch = detail::screen_scratch_for(size, 3);
  std::uint64_t* const need = scratch.need;
  std::uint8_t* const high = scratch.bytes;
  std::uint8_t* const t1 = high + size;
  std::uint8_t* const t2 = t1 + size;
  detail::strided_extreme<true>(b + lo, starts, 1, w, high + lo, t1 + lo, t2 + lo);
  const std::size_t a1 = first - g - w;  // lag window start of the first CUT
  const std::size_t a2 = first + g + 1;  // its lead window start
  if (!detail::smaller_reach_flags(b + first, high + a1, high + a2, count, screen.lag, need))
    return true;

  // The CUTs the bytes leave: window sums, the sum screen (vi_screen's test), then the
  // switch with the sums of squares of their windows. Direct sums for a few CUTs; when many
  // are left (weak thresholds), the split block sums of the whole row are cheaper.
  std::size_t left = 0;
  for (std::size_t q = 0; q < (count + 63) / 64; ++q)
    left += static_cast<std::size_t>(std::popcount(need[q]));
  const bool direct = 16 * left < hi - lo;
  thread_local std::vector<double> sums;
  double* const suf =
      direct ? nullptr : (sums.resize(std::max(sums.size(), 2 * size)), sums.data());
  double* const pre = direct ? nullptr : suf + size;
  if (!direct) detail::split_sums(p, lo, hi, w, suf, pre, [](double x) { return x; });
  const auto window = [&](std::size_t a) {
    return direct ? detail::window_sum(p + a, w) : suf[a] + pre[a + w];
  };
  const double wd = static_cast<double>(w);
  const double bound_scale = (1.0 - detail::vi_screen_margin(w)) / wd;
  const bool as_coded = r.mode == fidelity::as_coded;
  const detail::vi_switch sw{as_coded ? 2.0 * wd : wd, k_vi,    k_mr, 1.0 / wd,
                             1.0 / (2.0 * wd),         as_coded};
  for (std::size_t i0 = 0; i0 < count; i0 += 64) {
    for (std::uint64_t word = need[i0 / 64]; word != 0; word &= word - 1) {
      const std::size_t i = i0 + static_cast<std::size_t>(std::countr_zero(word));
      const double sl = window(a1 + i);
      const double sr = window(a2 + i);
      if (std::max(sl, sr) <= std::numeric_limits<double>::max() &&
          p[first + i] <= f.scale * (std::min(sl, sr) * bound_scale))
        continue;
      decide(i, switched_z(r, sw, first + i, sl, sr,
                           [&](std::size_t a) { return detail::window_sum<true>(p + a, w); }));
    }
  }
  return true;
}

template <class Rule>
inline void variability_index::estimate_row(const row_context& r, std::span<double> z,
                                            const Rule& rule) const {
  if constexpr (LinearRule<Rule>) {
    if (screen_row<true>(r, rule, z, [&](std::size_t i, double zi) { z[i] = zi; })) return;
  }
  estimate_row(r, z);
}

template <class Rule, class Decide>
inline bool variability_index::decide_row(const row_context& r, const Rule& rule,
                                          std::span<cell_state> states, Decide&& decide) const {
  if constexpr (LinearRule<Rule>) {
    // S = T*Z only: a CUT the bound settles is clear (cut <= T*z), so every state starts clear
    const linear_form f = rule.linear();
    if (f.offset == 0.0 && !f.skip_below_offset) {
      std::fill(states.begin(), states.end(), cell_state::clear);
      if (f.scale >= 0.0 && byte_screen_row(r, f, decide)) return true;
      if (screen_row<false>(r, rule, {}, decide)) return true;
    }
  }
  return false;
}

}  // namespace radar_extract::cfar
