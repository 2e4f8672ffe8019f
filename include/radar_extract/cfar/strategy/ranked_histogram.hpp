// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include <radar_extract/cfar/concepts.hpp>
#include <radar_extract/cfar/detail/count_below.hpp>
#include <radar_extract/cfar/detail/level_histogram.hpp>
#include <radar_extract/cfar/detail/open_blocks.hpp>
#include <radar_extract/cfar/detail/order_prescreen.hpp>
#include <radar_extract/cfar/linear_form.hpp>

namespace radar_extract::cfar::strategy {

/// @brief For a RankedEstimator (OS, TM) on 8-bit scans with a MonotoneLaw: exact order
/// statistics / trimmed means of each row from a sliding 256-level histogram (ranking bytes
/// ranks powers). With a MonotoneRule a pre-screen decides most CUTs from a lower bound of
/// the rank's level, without the exact Z (detail/order_prescreen.hpp); with a
/// DetectedPowerGrouping a row whose early decisions are never `detected` is not even
/// converted to power (each exactly decided CUT stores its own).
///
/// With guard cells the histogram counts the window alone (four updates per step); without,
/// the window and the CUT (two updates per step, the CUT leaving only for an exact CUT). The
/// cursor kept on the screened rank is a *lower bound* of the level there (it only moves down
/// in the loop; the CUT's count can only lower it), which is all the pre-screen needs to clear
/// most CUTs. The remaining CUTs settle the cursor exactly and compute Z exactly (a trimmed
/// mean sums its ranks in rank order). (Counting the guard cells too and moving them out and
/// back in per exact CUT cost the paper rows 1.3-1.5x the instructions: docs/performance.md.)
template <class Job, class Grouping>
class ranked_histogram {
  using Law = typename Job::law_type;
  using Rule = typename Job::rule_type;

 public:
  explicit ranked_histogram(const Job& job)
      : job_(job),
        screened_(screen_rank(job)),
        screen_(make_prescreen(job, screened_)),
        bracket_(make_bracket(job)),
        low_scale_((1.0 - bracket_) / rank_count(job)),
        high_scale_((1.0 + bracket_) / rank_count(job)),
        levels_(detail::make_block_levels(screen_, screened_)) {
    if constexpr (Job::authors_tie_policy) {
      if (job.authors_ties()) leave_authors_ties_to_exact_path();
    }
    reads_power_ = !(DetectedPowerGrouping<Grouping> && screen_.uniform &&
                     screen_.uniform_state != cell_state::detected);
  }

  /// False when the grouping gets each detected CUT's power from the exact path.
  [[nodiscard]] bool reads_power() const noexcept { return reads_power_; }

  /// One row at a time: interleaving rows does not pay for histograms (measured).
  template <class Group>
  void decide(std::size_t a0, std::size_t nb, Group&& group) const {
    for (std::size_t r = 0; r < nb; ++r) row(a0 + r, r);
    for (std::size_t r = 0; r < nb; ++r) group(a0 + r, r, job_.block_states(r));
  }

 private:
  /// The pre-screen; a rule not known to be monotone in Z gets none.
  [[nodiscard]] static detail::order_prescreen make_prescreen(
      const Job& job, [[maybe_unused]] std::size_t screened) {
    if constexpr (MonotoneRule<Rule>) {
      const rank_range rr = job.estimator.ranks(2 * job.window.cells, job.mode);
      return detail::make_order_prescreen(job.rule, Law::table(), rr.last - rr.first,
                                          rr.last - screened);
    } else {
      detail::order_prescreen p;
      p.from.fill(256);
      p.block_from.fill(256);
      return p;
    }
  }

  /// The rank whose level the cursor bounds and the pre-screen tests: `first` for OS and
  /// for a rule without a pre-screen; for TM a higher rank when its level pays for the
  /// smaller share of the mean it bounds (detail::screen_rank).
  [[nodiscard]] static std::size_t screen_rank(const Job& job) {
    const rank_range rr = job.estimator.ranks(2 * job.window.cells, job.mode);
    if constexpr (MonotoneRule<Rule>) {
      return detail::screen_rank(Law::table(), rr.first, rr.last);
    } else {
      return rr.first;
    }
  }

  /// The pre-screen decides early on exact powers: a CUT level whose first early level `from`
  /// is an authors' near tie is moved one level up, so that cell reaches the exact path.
  /// Above the band the two tests agree (levels are 0.5 dB apart), so one step suffices.
  void leave_authors_ties_to_exact_path() noexcept {
    const auto& v = Law::table();
    for (std::size_t b = 0; b < 256; ++b)
      while (screen_.from[b] <= 255 && job_.near_authors_tie(v[b], v[screen_.from[b]]))
        ++screen_.from[b];
    detail::set_block_from(screen_);
    levels_ = detail::make_block_levels(screen_, screened_);
  }

  /// Decides the CUTs of scan azimuth a (block row r) into the block's states.
  void row(std::size_t a, std::size_t r) const {
    if (job_.window.guard == 0) {
      row<true>(a, r);
    } else {
      row<false>(a, r);
    }
  }

  /// row() for a histogram that holds the CUT with the window (HoldsCut: no guard cells) or
  /// the window alone.
  template <bool HoldsCut>
  void row(std::size_t a, std::size_t r) const {
    const detail::order_prescreen& screen = screen_;
    const bin_span cuts = job_.cuts;
    const std::size_t g = job_.window.guard;
    const std::size_t n = job_.window.cells;
    const rank_range rr = job_.estimator.ranks(2 * n, job_.mode);
    const bool single = rr.last == rr.first + 1;
    const std::size_t screened = screened_;  // the rank `lo` bounds
    const auto& v = Law::table();
    const std::uint8_t* b = job_.scan.row(a).data();
    double* p = job_.power(r);
    cell_state* st = job_.block_states(r).data();
    auto& c = job_.ws.counts[0];
    c.fill(0);
    const std::size_t reach =
        g + n;  // the window of CUT j: [j - reach, j + reach] less [j - g, j + g]
    const std::size_t lag_end =
        HoldsCut ? 1 : 0;  // the histogram's lag side ends at j - g + lag_end
    const auto fill = [&](std::size_t j) {
      if constexpr (HoldsCut) {
        detail::add_levels(c, b + j - reach, 2 * reach + 1);  // one run: the CUT with the window
      } else {
        detail::add_levels(c, b + j - reach, n);
        detail::add_levels(c, b + j + g + 1, n);
      }
    };
    const std::size_t j0 = cuts.first - 1;
    fill(j0);
    detail::rank_cursor<false> lo;
    lo.reset(screened);
    lo.settle_down(c, v);
    std::size_t at = j0;  // the histogram holds the window of CUT `at`
    // One CUT: the window slides from j - 1 to j, the bound follows, and the CUT is
    // decided early or exactly. (Forced inline: g++ 12 otherwise calls it per CUT for OS,
    // 15 % slower, measured.)
    const auto step = [&](std::size_t j, auto uniform_tag) __attribute__((always_inline)) {
      constexpr bool uniform = decltype(uniform_tag)::value;
      const std::uint8_t lag_out = b[j - reach - 1];
      const std::uint8_t lead_in = b[j + reach];
      --c[lag_out];
      ++c[lead_in];
      lo.on_remove(lag_out, v);
      lo.on_add(lead_in, v);
      if constexpr (!HoldsCut) {
        const std::uint8_t lag_in = b[j - g - 1];
        const std::uint8_t lead_out = b[j + g];
        ++c[lag_in];
        --c[lead_out];
        lo.on_add(lag_in, v);
        lo.on_remove(lead_out, v);
      }
      lo.settle_down_with_room(c, v);
      const std::uint8_t cut_level = b[j];
      if (lo.level >= screen.from[cut_level]) {
        if constexpr (!uniform) st[j - cuts.first] = screen.state[cut_level];
        return;
      }
      if constexpr (HoldsCut) {
        --c[cut_level];
        lo.on_remove(cut_level, v);
      }
      lo.settle(c, v);
      const double cut = v[b[j]];
      p[j] = cut;  // (the row's power may not be converted: see reads_power)
      cell_state decision;
      if (lo.level >= screen.from[cut_level]) {
        decision = screen.state[cut_level];  // the exact level of rank `first` suffices
      } else if (single) {
        const double z = v[lo.level];
        decision = job_.rule.decide(cut, z);
        if constexpr (Job::authors_tie_policy) {
          if (job_.authors_ties() && job_.near_authors_tie(cut, z))
            decision =
                job_.authors_decision(static_cast<float>(b[j]), static_cast<float>(lo.level));
        }
      } else {
        decision = trimmed_decision(c, v, lo, rr, cut);
      }
      st[j - cuts.first] = decision;
      if constexpr (HoldsCut) {
        ++c[cut_level];
        lo.on_add(cut_level, v);
        lo.settle_down(c, v);
      }
    };
    if (!screen.uniform) {
      for (std::size_t j = cuts.first; j < cuts.last; ++j) step(j, std::false_type{});
      return;
    }
    // With one early state for all (the usual case: `clear`), the row is filled with it
    // first and the common case stores nothing. Blocks of 16 CUTs are screened at once
    // without the histogram: when the union of their spans holds at most `first` cells
    // below `block_from[strongest CUT]`, every CUT's window has its rank `first` at or
    // above its own `from` level. The histogram skips such blocks and catches up (slides,
    // or is rebuilt after a long skip) only where a CUT needs it; the cursor keeps its
    // level and recounts the cells below it from the bytes.
    std::memset(st, static_cast<int>(screen.uniform_state), cuts.size());
    constexpr std::size_t block = detail::prescreen_block;
    const auto catch_up = [&](std::size_t to) {  // the histogram to the window of CUT `to`
      if (to == at) return;
      constexpr std::size_t per_slide = HoldsCut ? 2 : 4;  // updates per slide step
      if (per_slide * (to - at) > 2 * n + 64) {
        c.fill(0);
        fill(to);
      } else {
        // the CUTs at + 1 .. to: each one's b[k - reach - 1] out, b[k + reach] in (and
        // b[k - g - 1] in, b[k + g] out), run by run. With a window shorter than the step a
        // count can pass below zero in between (a level removed before it is added); the
        // counts are unsigned, so that wraps and the end counts are still exact
        const std::size_t d = to - at;
        detail::remove_levels(c, b + at - reach, d);
        detail::add_levels(c, b + at + reach + 1, d);
        if constexpr (!HoldsCut) {
          detail::add_levels(c, b + at - g, d);
          detail::remove_levels(c, b + at + g + 1, d);
        }
      }
      at = to;
      lo.below = detail::count_below(b + to - reach, n + lag_end, lo.level) +
                 detail::count_below(b + to + g + 1, n, lo.level);
      lo.settle_down(c, v);
    };
    // The blocks are screened 64 at a time before any step (detail::open_blocks: one pass,
    // no data-dependent branch), then only the open ones are visited.
    std::size_t j = cuts.first;
    while (j + block <= cuts.last) {
      const std::size_t count = std::min<std::size_t>(64, (cuts.last - j) / block);
      for (std::uint64_t open = detail::open_blocks(screen, levels_, b, j, count, reach); open != 0;
           open &= open - 1) {
        const std::size_t k0 = j + block * static_cast<std::size_t>(std::countr_zero(open));
        catch_up(k0 - 1);
        for (std::size_t k = k0; k < k0 + block; ++k) step(k, std::true_type{});
        at = k0 + block - 1;
      }
      j += count * block;
    }
    if (j < cuts.last) catch_up(j - 1);
    for (; j < cuts.last; ++j) step(j, std::true_type{});
  }

  /// The number of ranks the estimate averages.
  [[nodiscard]] static double rank_count(const Job& job) {
    const rank_range rr = job.estimator.ranks(2 * job.window.cells, job.mode);
    return static_cast<double>(rr.last - rr.first);
  }

  /// Relative half-width of a bracket around the per-level mean that holds the rank-order
  /// mean (both are within (terms + 1) * 2^-53 of the exact mean of non-negative values,
  /// doubled for margin); 0 when there is none: a rule not known to be monotone in Z, a
  /// single rank (OS, exact anyway), or a table with negative or infinite values.
  [[nodiscard]] static double make_bracket(const Job& job) {
    if constexpr (MonotoneRule<Rule>) {
      const rank_range rr = job.estimator.ranks(2 * job.window.cells, job.mode);
      const std::size_t terms = rr.last - rr.first;
      const auto& v = Law::table();
      const double rel = static_cast<double>(2 * terms + 8) * 0x1p-52;
      if (terms > 1 && v[0] >= 0.0 && std::isfinite(v[255] * static_cast<double>(terms)) &&
          rel < 1e-3)
        return rel;
    }
    static_cast<void>(job);
    return 0.0;
  }

  /// The rule's decision on the trimmed mean of the settled window, the cursor `at` being
  /// exact on its rank r (first <= r < last). Ranks [r, last) are summed one product per
  /// level walking up from it (a few levels: the top ranks carry most of the mean); ranks
  /// [first, r) lie in [0, v[at.level]], so Z is bracketed by up / terms and (up + (r - first)
  /// v[at.level]) / terms, and when the rule gives one state over both (widened by the
  /// bracket) that is the decision. Else the walk goes on down to rank first: from the
  /// per-level sum when one state holds over the bracket around it (so also at the rank-order
  /// mean, a monotone rule's decision being monotone in Z), else from the ranks summed one by
  /// one in rank order, bit-equal to the plain estimate over the sorted window. Either way the
  /// plain estimator's decision. (Per-level sums of non-negative values, in any order, lie
  /// within a relative (terms + 3) * 2^-53 of the exact sum; the bracket is wider.)
  [[nodiscard]] cell_state trimmed_decision(const detail::level_counts& c,
                                            const std::array<double, 256>& v,
                                            const detail::rank_cursor<false>& at, rank_range rr,
                                            double cut) const {
    std::size_t l = at.level;
    double up = 0.0;
    if (bracket_ > 0.0) {
      // the ranks [r, last) left, taken level by level: min(count, left) of each (the same
      // products as min(top, last) - min(top before, last), in fewer instructions)
      std::size_t left = rr.last - at.rank;
      std::size_t take = std::min<std::size_t>(at.below + c[l] - at.rank, left);
      up = static_cast<double>(static_cast<std::int64_t>(take)) * v[l];
      left -= take;
      // Four levels a step with no branch inside (the walk's exit mispredicted ~0.7 times
      // per exact CUT): past rank `last` a level adds 0 * v[l] = +0.0, so `up` keeps its bits.
      while (left > 0 && l + 4 <= 255) {
        for (std::size_t k = 0; k < 4; ++k) {
          take = std::min<std::size_t>(c[++l], left);
          up += static_cast<double>(static_cast<std::int64_t>(take)) * v[l];  // no sign test
          left -= take;
        }
      }
      while (left > 0) {
        take = std::min<std::size_t>(c[++l], left);
        up += static_cast<double>(static_cast<std::int64_t>(take)) * v[l];
        left -= take;
      }
      const double rest = static_cast<double>(at.rank - rr.first) * v[at.level];
      cell_state s;
      if (same_state(cut, up * low_scale_, (up + rest) * high_scale_, s)) return s;
    }
    // down from rank r to the level holding rank first (below <= first < below + c[l]),
    // the ranks [first, below) left taken level by level
    l = at.level;
    std::size_t below = at.below;
    std::size_t left = below > rr.first ? below - rr.first : 0;
    double down = static_cast<double>(at.rank - (below > rr.first ? below : rr.first)) * v[l];
    for (std::size_t walked = 1; left > 0; ++walked) {
      const std::size_t take = std::min<std::size_t>(c[--l], left);
      down += static_cast<double>(static_cast<std::int64_t>(take)) * v[l];
      below -= c[l];
      left -= take;
      // every fourth level: the ranks [first, below) left lie in [0, v[l - 1]] (a
      // non-decreasing table); the power laws' geometric tables make that share small soon
      if (bracket_ > 0.0 && walked % 4 == 0 && left > 0) {
        const double part = down + up;
        const double rest = static_cast<double>(static_cast<std::int64_t>(left)) * v[l - 1];
        cell_state s;
        if (same_state(cut, part * low_scale_, (part + rest) * high_scale_, s)) return s;
      }
    }
    if (bracket_ > 0.0) {
      const double sum = down + up;
      cell_state s;
      if (same_state(cut, sum * low_scale_, sum * high_scale_, s)) return s;
    }
    const double terms = static_cast<double>(rr.last - rr.first);
    return job_.rule.decide(cut, detail::ranked_sum(c, v, l, below, rr.first, rr.last) / terms);
  }

  /// True when the rule gives one state, `s`, at both ends of [zl, zh] (zl <= zh), so, being
  /// monotone, at every Z in between. A LinearRule's `decide` is exactly its form, so both
  /// comparisons are made as that form and joined before the one branch on their agreement
  /// (g++ turns two `decide` calls into two data-dependent branches, which mispredicted ~60 k
  /// times per three Oxford scans on TM F1 paper, docs/performance.md).
  [[nodiscard]] bool same_state(double cut, double zl, double zh, cell_state& s) const noexcept {
    if constexpr (LinearRule<Rule>) {
      const linear_form f = job_.rule.linear();
      if (f.skip_below_offset && cut < f.offset) {
        // Whatever Z is. A safety path: the pre-screen already decides such cells (their
        // `decide` is skipped at every Z), so no test reaches it; kept so that the function
        // is exact on its own.
        s = cell_state::skipped;
        return true;
      }
      const bool low = cut > f.scale * zl + f.offset;
      const bool high = cut > f.scale * zh + f.offset;
      s = high ? cell_state::detected : cell_state::clear;
      return low == high;
    } else {
      s = job_.rule.decide(cut, zh);
      return job_.rule.decide(cut, zl) == s;
    }
  }

  Job job_;
  std::size_t screened_;
  detail::order_prescreen screen_;
  double bracket_ = 0.0;
  /// (1 -+ bracket_) / terms: a per-level sum times these is the bracket's low / high end,
  /// with as many roundings as `sum / terms * (1 -+ bracket_)` (1 -+ bracket_ is exact), so
  /// the same bound; a product instead of a division on the path to each decision.
  double low_scale_ = 0.0;
  double high_scale_ = 0.0;
  detail::block_levels levels_;  ///< screen_'s entries for detail::open_blocks
  bool reads_power_ = true;
};

}  // namespace radar_extract::cfar::strategy
