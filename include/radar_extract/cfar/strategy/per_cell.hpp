// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <span>

#include <radar_extract/cfar/reference_cells.hpp>

namespace radar_extract::cfar::strategy {

/// @brief The definition itself, for any ClutterEstimator: Z = `estimate` on each CUT's
/// reference cells, then the per-cell decision. The last in the priority list.
template <class Job>
struct per_cell {
  Job job;

  [[nodiscard]] static constexpr bool reads_power() noexcept { return true; }

  /// Decides rows a0 .. a0+nb-1 (block rows 0 .. nb-1), handing each to `group(a, r, states)`.
  template <class Group>
  void decide(std::size_t a0, std::size_t nb, Group&& group) const {
    const std::size_t g = job.window.guard;
    const std::size_t n = job.window.cells;
    for (std::size_t r = 0; r < nb; ++r) {
      const std::span<const double> p(job.power(r), job.bins());
      const std::span<double> z = job.z(r);
      for (std::size_t j = job.cuts.first; j < job.cuts.last; ++j) {
        const reference_cells c{p.subspan(j - g - n, n), p.subspan(j + g + 1, n), p[j], job.mode};
        z[j - job.cuts.first] = static_cast<double>(job.estimator.estimate(c));
      }
      const std::span<cell_state> st = job.row_states();
      job.decide_cuts(job.scan.row(a0 + r), p.data(), z, st);
      group(a0 + r, r, st);
    }
  }
};

}  // namespace radar_extract::cfar::strategy
