// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <vector>

#include <radar_extract/cfar/detail/block_sums.hpp>
#include <radar_extract/cfar/minimum_selected.hpp>

namespace radar_extract::cfar {

inline void minimum_selected::estimate_row(const row_context& r, std::span<double> z) const {
  const std::size_t g = r.window.guard;
  const std::size_t w = r.window.cells;
  const std::size_t terms = w - m;
  const std::size_t lo = r.cuts.first - g - w;  // first bin any window touches
  const std::size_t hi = r.cuts.last + g + w;   // one past the last
  // Per-thread scratch, grown to the longest row and reused (no allocation per azimuth).
  thread_local std::vector<double> mins;
  thread_local std::vector<double> pre;
  thread_local std::vector<double> suf;
  if (mins.size() < r.power.size()) {
    mins.resize(r.power.size());
    pre.resize(r.power.size());
    suf.resize(r.power.size());
  }
  for (std::size_t i = lo; i + m < hi; ++i) mins[i] = std::min(r.power[i], r.power[i + m]);
  // left sums mins[j-g-w ..+terms), right mins[j+g+1 ..+terms)
  const detail::block_sums sums(mins, lo, hi - m, terms, pre, suf);
  const double denom = static_cast<double>(2 * terms);
  for (std::size_t j = r.cuts.first; j < r.cuts.last; ++j)
    z[j - r.cuts.first] = (sums.window(j - g - w) + sums.window(j + g + 1)) / denom;
}

}  // namespace radar_extract::cfar
