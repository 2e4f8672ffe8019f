// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <span>

#include <radar_extract/cfar/detail/block_sums.hpp>
#include <radar_extract/cfar/reference_cells.hpp>

namespace radar_extract::cfar::strategy {

/// @brief For a SquareSumEstimator: `from_sums` with the window sums and sums of squares
/// from cancellation-free block sums (squares span 50 decades, where running sums would
/// cancel), then the per-cell decision.
template <class Job>
struct block_sums {
  Job job;

  [[nodiscard]] static constexpr bool reads_power() noexcept { return true; }

  template <class Group>
  void decide(std::size_t a0, std::size_t nb, Group&& group) const {
    const std::size_t g = job.window.guard;
    const std::size_t n = job.window.cells;
    const bin_span cuts = job.cuts;
    auto& ws = job.ws;
    for (std::size_t r = 0; r < nb; ++r) {
      const std::span<const double> p(job.power(r), job.bins());
      const std::span<double> z = job.z(r);
      const detail::block_sums_and_squares sum(p, cuts.first - g - n, cuts.last + g + n, n, ws.pre,
                                               ws.suf, ws.pre2, ws.suf2);
      window_sums s{0.0, 0.0, 0.0, 0.0, n, 0.0, job.mode};
      for (std::size_t j = cuts.first; j < cuts.last; ++j) {
        s.lag = sum.window(j - g - n);
        s.lead = sum.window(j + g + 1);
        s.lag_sq = sum.window_sq(j - g - n);
        s.lead_sq = sum.window_sq(j + g + 1);
        s.cut = p[j];
        z[j - cuts.first] = job.estimator.from_sums(s);
      }
      const std::span<cell_state> st = job.row_states();
      job.decide_cuts(job.scan.row(a0 + r), p.data(), z, st);
      group(a0 + r, r, st);
    }
  }
};

}  // namespace radar_extract::cfar::strategy
