// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <span>

#include <radar_extract/cfar/concepts.hpp>

namespace radar_extract::cfar::strategy {

/// @brief For a RowEstimator (MSCA, IS, VI): the estimator's own row pass. With
/// RowDecidingEstimator it first offers to decide the row itself (VI's pre-screen settles
/// most CUTs without Z); otherwise, or if it declines, it fills Z (with the bound rule when
/// RuleAwareRowEstimator) and the row takes the per-cell decision.
template <class Job>
struct row_estimator {
  using Estimator = typename Job::estimator_type;
  using Rule = typename Job::rule_type;
  Job job;

  [[nodiscard]] static constexpr bool reads_power() noexcept { return true; }

  template <class Group>
  void decide(std::size_t a0, std::size_t nb, Group&& group) const {
    for (std::size_t r = 0; r < nb; ++r) {
      const std::size_t a = a0 + r;
      const row_context ctx = job.context(a, r);
      const std::span<cell_state> st = job.row_states();
      if (!estimator_decides(ctx, st)) {
        const std::span<double> z = job.z(r);
        if constexpr (RuleAwareRowEstimator<Estimator, Rule>) {
          job.estimator.estimate_row(ctx, z, job.rule);
        } else {
          job.estimator.estimate_row(ctx, z);
        }
        job.decide_cuts(job.scan.row(a), job.power(r), z, st);
      }
      group(a, r, st);
    }
  }

 private:
  /// The estimator's `decide_row`, each CUT it leaves decided by `decide_checked`; false:
  /// declined (or not a RowDecidingEstimator).
  bool estimator_decides(const row_context& ctx, std::span<cell_state> st) const {
    if constexpr (RowDecidingEstimator<Estimator, Rule>) {
      const double* p = ctx.power.data();
      return job.estimator.decide_row(ctx, job.rule, st, [&](std::size_t i, double z) {
        st[i] = job.decide_checked(p, job.cuts.first + i, z);
      });
    } else {
      return false;
    }
  }
};

}  // namespace radar_extract::cfar::strategy
