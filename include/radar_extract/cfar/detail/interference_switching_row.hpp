// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <vector>

#include <radar_extract/cfar/detail/block_sums.hpp>
#include <radar_extract/cfar/detail/level_histogram.hpp>
#include <radar_extract/cfar/interference_switching.hpp>

namespace radar_extract::cfar {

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
  if (r.mode != fidelity::as_coded || r.levels.empty() || r.table == nullptr || n_ti >= w) {
    generic();
    return;
  }
  const auto& v = *r.table;
  const std::uint8_t* b = r.levels.data();
  // below[c] = number of levels whose power is < alpha * power(c) (a prefix: v is monotone)
  std::array<std::uint16_t, 256> below{};
  std::size_t t = 0;
  for (std::size_t c = 0; c < 256; ++c) {
    const double x = alpha * v[c];
    if (c > 0 && !(alpha * v[c - 1] <= x)) {  // not monotone in c: recount from scratch
      t = 0;
    }
    while (t < 256 && v[t] < x) ++t;
    while (t > 0 && !(v[t - 1] < x)) --t;
    below[c] = static_cast<std::uint16_t>(t);
  }
  thread_local std::vector<double> pre;
  thread_local std::vector<double> suf;
  if (pre.size() < r.power.size()) {
    pre.resize(r.power.size());
    suf.resize(r.power.size());
  }
  const std::size_t lo = r.cuts.first - g - w;
  const std::size_t hi = r.cuts.last + g + w;
  const detail::block_sums sums(r.power, lo, hi, w, pre, suf);
  detail::level_counts lag{};
  detail::level_counts lead{};
  detail::rank_cursor<false> lag_k;
  detail::rank_cursor<false> lead_k;
  const std::size_t j0 = r.cuts.first - 1;
  for (std::size_t i = j0 - g - w; i < j0 - g; ++i) ++lag[b[i]];
  for (std::size_t i = j0 + g + 1; i <= j0 + g + w; ++i) ++lead[b[i]];
  lag_k.reset(n_ti);
  lead_k.reset(n_ti);
  lag_k.settle(lag, v);
  lead_k.settle(lead, v);
  const double wd = static_cast<double>(w);
  for (std::size_t j = r.cuts.first; j < r.cuts.last; ++j) {
    const std::uint8_t lag_out = b[j - g - w - 1];
    const std::uint8_t lag_in = b[j - g - 1];
    const std::uint8_t lead_out = b[j + g];
    const std::uint8_t lead_in = b[j + g + w];
    --lag[lag_out];
    ++lag[lag_in];
    --lead[lead_out];
    ++lead[lead_in];
    lag_k.on_remove(lag_out, v);
    lag_k.on_add(lag_in, v);
    lead_k.on_remove(lead_out, v);
    lead_k.on_add(lead_in, v);
    lag_k.settle(lag, v);
    lead_k.settle(lead, v);
    const std::size_t cut_level = below[b[j]];
    const bool many_lag = lag_k.level < cut_level;    // n_a > n_ti
    const bool many_lead = lead_k.level < cut_level;  // n_b > n_ti
    double zj = 0.0;
    if (!many_lag && !many_lead) {
      zj = sums.window(j - g - w) + sums.window(j + g + 1) / (2.0 * wd);
    } else if (many_lag && many_lead) {
      const reference_cells c{r.power.subspan(j - g - w, w), r.power.subspan(j + g + 1, w),
                              r.power[j], r.mode};
      zj = estimate(c);
    } else if (!many_lag) {
      zj = sums.window(j - g - w) / wd;
    } else {
      zj = sums.window(j + g + 1) / wd;
    }
    z[j - r.cuts.first] = zj;
  }
}

}  // namespace radar_extract::cfar
