// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <type_traits>

#include <radar_extract/cfar/concepts.hpp>
#include <radar_extract/cfar/strategy/block_sums.hpp>
#include <radar_extract/cfar/strategy/per_cell.hpp>
#include <radar_extract/cfar/strategy/ranked_histogram.hpp>
#include <radar_extract/cfar/strategy/row_estimator.hpp>
#include <radar_extract/cfar/strategy/running_sums.hpp>
#include <radar_extract/cfar/strategy/sorted_window.hpp>

namespace radar_extract::cfar::strategy {

/// Priority tags, as xsimd's architecture tags: `priority<N>` converts to every lower one,
/// so among the overloads of `choose` whose constraints the policies meet, the highest
/// priority wins (an exact match beats a derived-to-base conversion, a nearer base a
/// farther one).
template <int N>
struct priority : priority<N - 1> {};
template <>
struct priority<0> {};

/// The highest priority of `choose`; the detector calls `choose(job, top_priority{})`.
using top_priority = priority<5>;

// The priority list, highest first: the first strategy whose concepts the policies model
// decides the scan. Each overload reads as "policies with these hooks get this strategy".

/// 5. The estimator's own row pass (MSCA, IS, VI).
template <class Grouping, class Job>
  requires RowEstimator<typename Job::estimator_type> row_estimator<Job> choose(
      const Job& job, priority<5> /*tag*/) {
    return {job};
  }

/// 4. Window sums and sums of squares from block sums (a SquareSumEstimator).
template <class Grouping, class Job>
  requires SquareSumEstimator<typename Job::estimator_type> block_sums<Job> choose(
      const Job& job, priority<4> /*tag*/) {
    return {job};
  }

/// 3. The authors' running sums (CA, GO, SO, BFAR).
template <class Grouping, class Job>
  requires RunningSumEstimator<typename Job::estimator_type> running_sums<Job, Grouping> choose(
      const Job& job, priority<3> /*tag*/) {
    return {job};
  }

/// 2. The sliding 256-level histogram: ranks on 8-bit samples under a monotone law (OS, TM).
template <class Grouping, class Job>
  requires RankedEstimator<typename Job::estimator_type> &&
      std::is_same_v<typename Job::sample_type, std::uint8_t> && MonotoneLaw<typename Job::law_type>
          ranked_histogram<Job, Grouping> choose(const Job& job, priority<2> /*tag*/) {
    return ranked_histogram<Job, Grouping>(job);
  }

/// 1. The sorted sliding window: ranks on any samples (OS, TM on float scans).
template <class Grouping, class Job>
  requires RankedEstimator<typename Job::estimator_type> sorted_window<Job> choose(
      const Job& job, priority<1> /*tag*/) {
    return {job};
  }

/// 0. The definition: `estimate` per CUT (any ClutterEstimator).
template <class Grouping, class Job>
per_cell<Job> choose(const Job& job, priority<0> /*tag*/) {
  return {job};
}

/// The strategy the detector runs for these policies (a type, for tests and docs).
template <class Grouping, class Job>
using chosen_t = decltype(choose<Grouping>(std::declval<const Job&>(), top_priority{}));

}  // namespace radar_extract::cfar::strategy
