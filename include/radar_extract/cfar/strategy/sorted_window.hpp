// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>

#include <radar_extract/cfar/reference_cells.hpp>

namespace radar_extract::cfar::strategy {

/// @brief For a RankedEstimator on any samples: a sorted sliding window (two cells out, two
/// in per CUT), Z the mean of its ranks `ranks(N, mode)` summed in rank order, then the
/// per-cell decision. Exact: the same values as `estimate` sorting each window.
template <class Job>
struct sorted_window {
  Job job;

  [[nodiscard]] static constexpr bool reads_power() noexcept { return true; }

  template <class Group>
  void decide(std::size_t a0, std::size_t nb, Group&& group) const {
    const std::size_t g = job.window.guard;
    const std::size_t n = job.window.cells;
    const bin_span cuts = job.cuts;
    const rank_range rr = job.estimator.ranks(2 * n, job.mode);
    auto& v = job.ws.sorted;
    const auto erase_one = [&v](double x) { v.erase(std::lower_bound(v.begin(), v.end(), x)); };
    const auto insert_one = [&v](double x) {
      v.insert(std::upper_bound(v.begin(), v.end(), x), x);
    };
    for (std::size_t r = 0; r < nb; ++r) {
      const double* p = job.power(r);
      const std::span<double> z = job.z(r);
      v.clear();
      const std::size_t j0 = cuts.first - 1;
      for (std::size_t i = j0 - g - n; i < j0 - g; ++i) v.push_back(p[i]);
      for (std::size_t i = j0 + g + 1; i <= j0 + g + n; ++i) v.push_back(p[i]);
      std::sort(v.begin(), v.end());
      for (std::size_t j = cuts.first; j < cuts.last; ++j) {
        erase_one(p[j - g - n - 1]);
        insert_one(p[j - g - 1]);
        erase_one(p[j + g]);
        insert_one(p[j + g + n]);
        double s = 0.0;
        for (std::size_t i = rr.first; i < rr.last; ++i) s += v[i];
        z[j - cuts.first] =
            rr.last == rr.first + 1 ? v[rr.first] : s / static_cast<double>(rr.last - rr.first);
      }
      const std::span<cell_state> st = job.row_states();
      job.decide_cuts(job.scan.row(a0 + r), p, z, st);
      group(a0 + r, r, st);
    }
  }
};

}  // namespace radar_extract::cfar::strategy
