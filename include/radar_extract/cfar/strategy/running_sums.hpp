// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <span>

#include <radar_extract/cfar/detail/workspace.hpp>
#include <radar_extract/cfar/reference_cells.hpp>

namespace radar_extract::cfar::strategy {

/// @brief For a RunningSumEstimator (CA, GO, SO, BFAR): the authors' running sums, per side
/// one cell in and one out, `s = s + in - out`, from CUT first-1; Z = `from_sums`, decided
/// with `rule.decide` at once (the running sums are the authors' own order of additions, so
/// no near-tie check is needed). The rows of a block advance together: each row's sum is a
/// serial chain of adds, and interleaving independent rows hides its latency while keeping
/// every row's operations (and result) unchanged.
template <class Job>
struct running_sums {
  Job job;

  [[nodiscard]] static constexpr bool reads_power() noexcept { return true; }

  template <class Group>
  void decide(std::size_t a0, std::size_t nb, Group&& group) const {
    constexpr std::size_t block = detail::workspace::rows;
    if (nb == block) {
      rows<block>(0);
    } else {
      for (std::size_t r = 0; r < nb; ++r) rows<1>(r);
    }
    for (std::size_t r = 0; r < nb; ++r) group(a0 + r, r, job.block_states(r));
  }

 private:
  /// The running sums of NB rows at once (block rows first_row ..).
  template <std::size_t NB>
  void rows(std::size_t first_row) const {
    const std::size_t g = job.window.guard;
    const std::size_t n = job.window.cells;
    const bin_span cuts = job.cuts;
    // (local references: the byte stores below may alias the job's members, not these)
    const auto& estimator = job.estimator;
    const auto& rule = job.rule;
    const std::size_t j0 = cuts.first - 1;
    const double* p[NB];
    cell_state* st[NB];
    double lag[NB];
    double lead[NB];
    for (std::size_t r = 0; r < NB; ++r) {
      p[r] = job.power(first_row + r);
      st[r] = job.block_states(first_row + r).data();
      lag[r] = 0.0;
      lead[r] = 0.0;
      for (std::size_t i = j0 - g - n; i < j0 - g; ++i) lag[r] += p[r][i];
      for (std::size_t i = j0 + g + 1; i <= j0 + g + n; ++i) lead[r] += p[r][i];
    }
    window_sums s{0.0, 0.0, 0.0, 0.0, n, 0.0, job.mode};
    for (std::size_t j = cuts.first; j < cuts.last; ++j) {
      for (std::size_t r = 0; r < NB; ++r) {
        lag[r] = lag[r] + p[r][j - g - 1] - p[r][j - g - n - 1];
        lead[r] = lead[r] + p[r][j + g + n] - p[r][j + g];
      }
      for (std::size_t r = 0; r < NB; ++r) {
        s.lag = lag[r];
        s.lead = lead[r];
        s.cut = p[r][j];
        st[r][j - cuts.first] = rule.decide(p[r][j], estimator.from_sums(s));
      }
    }
  }
};

}  // namespace radar_extract::cfar::strategy
