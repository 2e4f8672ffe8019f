// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

#include <radar_extract/cfar/concepts.hpp>
#include <radar_extract/cfar/detail/byte_power.hpp>
#include <radar_extract/cfar/detail/running_sum_rows.hpp>
#include <radar_extract/cfar/detail/workspace.hpp>
#include <radar_extract/cfar/linear_form.hpp>
#include <radar_extract/cfar/reference_cells.hpp>

namespace radar_extract::cfar::strategy {

/// @brief For a RunningSumEstimator (CA, GO, SO, BFAR): the authors' running sums, per side one
/// cell in and one out, `s = s + in - out`, from CUT first-1; Z = `from_sums`, decided with
/// `rule.decide` at once (the running sums are the authors' own order of additions, so no
/// near-tie check is needed). The rows of a block advance together: each row's sum is a serial
/// chain of adds, and interleaving independent rows hides its latency while keeping every row's
/// operations (and result) unchanged.
///
/// A DividedSumEstimator under a LinearRule takes detail/running_sum_rows.hpp instead: the same
/// sums, one row per SIMD lane (the block's eight rows) over an interleaved copy of the block's
/// power, and no division but for the cells near the threshold (decided by `from_sums`). On
/// 8-bit scans it converts the block's power itself: into the interleaved copy only, when the
/// Grouping reads the power of detected bins only (those are then copied to the rows), else
/// into the rows first.
template <class Job, class Grouping>
struct running_sums {
  Job job;

  using estimator_type = typename Job::estimator_type;
  using rule_type = typename Job::rule_type;
  static constexpr std::size_t block = detail::workspace::rows;
  /// The reciprocal kernel applies (a block is its sum_rows rows).
  static constexpr bool interleaved =
      DividedSumEstimator<estimator_type> && LinearRule<rule_type> && block == detail::sum_rows;
  /// 8-bit samples: the strategy converts the power (rows and interleaved copy at once).
  static constexpr bool converts_power =
      interleaved && std::is_same_v<typename Job::sample_type, std::uint8_t>;

  /// ... and the rows get the power of their detected bins only (DetectedPowerGrouping).
  static constexpr bool detected_power_only = converts_power && DetectedPowerGrouping<Grouping>;

  [[nodiscard]] static constexpr bool reads_power() noexcept { return !converts_power; }

  /// The kernel's view of the rule, made once per scan: on 8-bit rows with the bracket where
  /// `with_bracket` proves it exact for the law's table.
  detail::sum_rows_form form = kernel_form();

  template <class Group>
  void decide(std::size_t a0, std::size_t nb, Group&& group) const {
    if constexpr (interleaved) {
      if (nb == block) {
        interleaved_rows(a0);
        for (std::size_t r = 0; r < nb; ++r) group(a0 + r, r, job.block_states(r));
        return;
      }
      if constexpr (converts_power)
        for (std::size_t r = 0; r < nb; ++r) convert_row(a0 + r, job.power(r));
    }
    if (nb == block) {
      rows<block>(0);
    } else {
      for (std::size_t r = 0; r < nb; ++r) rows<1>(r);
    }
    for (std::size_t r = 0; r < nb; ++r) group(a0 + r, r, job.block_states(r));
  }

 private:
  /// Bins whose power the block reads: [cuts.first-1-reach, cuts.last+reach).
  [[nodiscard]] std::size_t lo() const noexcept { return job.cuts.first - 1 - job.window.reach(); }
  [[nodiscard]] std::size_t hi() const noexcept { return job.cuts.last + job.window.reach(); }

  [[nodiscard]] detail::sum_rows_form kernel_form() const noexcept {
    if constexpr (interleaved) {
      const linear_form f = job.rule.linear();
      const double divisor = job.estimator.divisor(job.window.cells);
      const detail::sum_rows_form plain{job.window.guard, job.window.cells, f.scale / divisor,
                                        f.offset};
      if constexpr (converts_power) {
        const auto& table = Job::law_type::table();
        return detail::with_bracket(plain, table.data(), table.size(), job.bins(), f.scale,
                                    divisor);
      } else {
        return plain;
      }
    } else {
      return {};
    }
  }

  /// Power of scan row a (8-bit samples) into `p` (absolute bins).
  void convert_row(std::size_t a, double* p) const {
    detail::byte_power(Job::law_type::table().data(), job.scan.row(a).data(), lo(), hi(), p);
  }

  /// The rows of block a0 through the reciprocal kernel; states into block_states. The
  /// interleaved power is made a chunk of bins at a time into a short buffer (the bins the next
  /// CUTs read), so that it is still in the L1 cache when the kernel reads it.
  void interleaved_rows(std::size_t a0) const {
    constexpr std::size_t rows = detail::sum_rows;
    constexpr std::size_t chunk = 256;  // bins made per step (8 rows: 16 kB)
    const std::size_t g = job.window.guard;
    const std::size_t n = job.window.cells;
    const bin_span cuts = job.cuts;
    const std::size_t b0 = lo();
    const std::size_t b1 = hi();
    const std::size_t span = 2 * (g + n) + 2;  // the bins one CUT's sums read
    const std::size_t capacity = span - 1 + chunk;
    double* q = aligned_buffer(rows * (b1 - b0));  // interleaved power of bins base ..,
                                                   // q[rows * (j - base) + r]
    std::array<double*, rows> p{};
    for (std::size_t r = 0; r < rows; ++r) p[r] = job.power(r);
    const double* table = nullptr;
    std::array<const std::uint8_t*, rows> in{};
    std::array<const double*, rows> rows_power{};
    if constexpr (detected_power_only) {
      table = Job::law_type::table().data();
      for (std::size_t r = 0; r < rows; ++r) in[r] = job.scan.row(a0 + r).data();
    } else {
      if constexpr (converts_power)
        for (std::size_t r = 0; r < rows; ++r) convert_row(a0 + r, p[r]);
      for (std::size_t r = 0; r < rows; ++r) rows_power[r] = p[r];
    }
    // the power of bin j of row r, as the rows hold it (equal to the interleaved copy)
    const auto power = [&](std::size_t r, std::size_t j) {
      if constexpr (detected_power_only) {
        return table[in[r][j]];
      } else {
        return p[r][j];
      }
    };
    // the next block's rows, whose bytes are fetched while this block's are read (the scan
    // is usually not in the cache: each row's first bytes otherwise wait on memory)
    std::array<const std::uint8_t*, rows> next_in{};
    if constexpr (detected_power_only)
      for (std::size_t r = 0; r < rows; ++r)
        next_in[r] =
            a0 + rows + r < job.scan.azimuth_count ? job.scan.row(a0 + rows + r).data() : nullptr;
    // Bins [from, to) into the buffer, which starts at bin `base`: on 8-bit rows their samples,
    // interleaved (the kernel makes their power: level_source), else their power.
    std::uint8_t* bytes = nullptr;
    if constexpr (detected_power_only) bytes = byte_buffer();
    const auto make = [&](std::size_t from, std::size_t to, std::size_t base) {
      if constexpr (detected_power_only) {
        detail::prefetch_rows(next_in, from, to);
        detail::interleave_bytes(in, from, to, bytes + rows * (from - base));
      } else {
        detail::interleave_rows(rows_power, from, to, q + rows * (from - base));
      }
    };
    const auto& estimator = job.estimator;
    const auto& rule = job.rule;
    const linear_form f = rule.linear();
    detail::row_bits* detected = job.ws.masks.data();
    detail::row_bits* skipped = job.ws.skip_masks.data();
    constexpr auto simd_path = radar_extract::detail::simd::path::best;
    // CUT i reads bins [b0 + i, b0 + i + span): CUTs [i, end) need the buffer up to bin b0 +
    // end - 1 + span; then the buffer slides to start at bin b0 + end.
    std::size_t base = b0;
    std::size_t made = std::min(b1, base + capacity);
    make(b0, made, base);
    // (the power of the bins before the first CUT's entering lead bin; the kernel makes the rest)
    if constexpr (detected_power_only) detail::byte_power(table, bytes, 0, rows * (span - 1), q);
    // the half sums of CUT first-1 (bins b0 + [0, n) and b0 + [n + 2g + 1, span - 1)), in the
    // definition's order, from the buffer
    std::array<double, rows> lag{};
    std::array<double, rows> lead{};
    detail::add_bins(q, 0, n, lag);
    detail::add_bins(q, n + 2 * g + 1, span - 1, lead);
    for (std::size_t i = 0; i < cuts.size();) {
      const std::size_t end = std::min(cuts.size(), made + 1 - span - b0);
      double* q0 = q + rows * (cuts.first + i - base);
      detail::level_source levels;
      if constexpr (detected_power_only) levels = {table, bytes + rows * (cuts.first + i - base)};
      const auto exact = [&](std::size_t k, std::size_t r, double lag_sum, double lead_sum) {
        const double cut = power(r, cuts.first + i + k);
        const window_sums s{lag_sum, lead_sum, 0.0, 0.0, n, cut, job.mode};
        return rule.decide(cut, estimator.from_sums(s));
      };
      if (f.skip_below_offset) {
        detail::running_sum_rows<estimator_type::combined, true>(q0, end - i, form, lag, lead,
                                                                 detected + i, skipped + i, exact,
                                                                 simd_path, true, levels);
      } else {
        detail::running_sum_rows<estimator_type::combined, false>(q0, end - i, form, lag, lead,
                                                                  detected + i, skipped + i, exact,
                                                                  simd_path, true, levels);
      }
      i = end;
      if (i == cuts.size()) break;
      const std::size_t next = b0 + i;
      std::memmove(q, q + rows * (next - base), rows * (made - next) * sizeof(double));
      base = next;
      const std::size_t more = std::min(b1, base + capacity);
      make(made, more, base);
      made = more;
    }
    if (!f.skip_below_offset) skipped = nullptr;
    for (std::size_t r = 0; r < rows; ++r)
      detail::states_of_row(detected, skipped, cuts.size(), r, job.block_states(r).data());
    // the detected bins' power, found in the bits (eight CUTs of all rows per word)
    if constexpr (detected_power_only) {
      const std::size_t m = cuts.size();
      for (std::size_t i = 0; i < m; i += 8) {
        std::uint64_t word = 0;
        if (i + 8 <= m) {
          std::memcpy(&word, detected + i, 8);
        } else {
          for (std::size_t k = i; k < m; ++k) word |= std::uint64_t{detected[k]} << (8 * (k - i));
        }
        for (; word != 0; word &= word - 1) {
          const auto bit = static_cast<std::size_t>(std::countr_zero(word));
          const std::size_t j = cuts.first + i + bit / rows;
          p[bit % rows][j] = power(bit % rows, j);
        }
      }
    }
  }

  /// The workspace's z buffer as `count` doubles, from a 64-byte boundary when it has the room
  /// (the kernel's loads of eight doubles then never straddle two cache lines).
  [[nodiscard]] double* aligned_buffer(std::size_t count) const noexcept {
    std::vector<double>& z = job.ws.z;
    const auto misaligned = reinterpret_cast<std::uintptr_t>(z.data()) % 64;
    const std::size_t skip = misaligned == 0 ? 0 : (64 - misaligned) / sizeof(double);
    return skip + count <= z.size() ? z.data() + skip : z.data();
  }

  /// Scratch for the block's interleaved samples (rows x the bins of a block, as bytes): the
  /// block's states, which are written only after the kernel has read them.
  [[nodiscard]] std::uint8_t* byte_buffer() const noexcept {
    static_assert(sizeof(cell_state) == 1);
    return reinterpret_cast<std::uint8_t*>(job.ws.states.data());
  }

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
