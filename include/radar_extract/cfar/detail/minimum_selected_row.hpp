// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <vector>

#include <radar_extract/cfar/detail/switching_simd.hpp>
#include <radar_extract/cfar/detail/switching_split_sums.hpp>
#include <radar_extract/cfar/minimum_selected.hpp>

namespace radar_extract::cfar {

inline void minimum_selected::estimate_row(const row_context& r, std::span<double> z) const {
  const std::size_t g = r.window.guard;
  const std::size_t w = r.window.cells;
  const std::size_t terms = w - m;
  const std::size_t lo = r.cuts.first - g - w;  // first bin any window touches
  const std::size_t hi = r.cuts.last + g + w;   // one past the last
  // Per-thread scratch, grown to the longest row and reused (no allocation per azimuth).
  thread_local std::vector<double> scratch;
  const std::size_t size = r.power.size() + 1;
  if (scratch.size() < 3 * size) scratch.resize(3 * size);
  double* const mins = scratch.data();
  double* const suf = mins + size;
  double* const pre = suf + size;
  const double* const p = r.power.data();
  detail::pairwise_min(p + lo, p + lo + m, mins + lo, hi - m - lo);
  // left window: mins[j-g-w ..+terms), right: mins[j+g+1 ..+terms), each suf[a] + pre[a+terms]
  detail::split_sums(mins, lo, hi - m, terms, suf, pre, [](double x) { return x; });
  const double scale = 1.0 / static_cast<double>(2 * terms);
  const std::size_t count = r.cuts.size();
  const double* const sl = suf + (r.cuts.first - g - w);
  const double* const pl = pre + (r.cuts.first - g - w + terms);
  const double* const sr = suf + (r.cuts.first + g + 1);
  const double* const pr = pre + (r.cuts.first + g + 1 + terms);
  detail::mean_of_two_windows(sl, pl, sr, pr, scale, z.data(), count);
}

}  // namespace radar_extract::cfar
