// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <array>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/affine_threshold.hpp>
#include <radar_extract/cfar/concepts.hpp>
#include <radar_extract/cfar/detail/open_blocks.hpp>
#include <radar_extract/cfar/detail/order_prescreen.hpp>
#include <radar_extract/cfar/detector_law.hpp>
#include <radar_extract/cfar/identity_law.hpp>
#include <radar_extract/cfar/scaled_threshold.hpp>

namespace cfar = radar_extract::cfar;
namespace d = radar_extract::cfar::detail;
using table = std::array<double, 256>;

namespace {

/// A rule the pre-screen must not trust (not known to be monotone in Z).
struct odd_rule {
  [[nodiscard]] cfar::cell_state decide(double cut, double z) const noexcept {
    return static_cast<int>(z) % 2 == 0 && cut > z ? cfar::cell_state::detected
                                                   : cfar::cell_state::clear;
  }
};

const std::vector<std::pair<const char*, const table*>>& laws() {
  static const std::vector<std::pair<const char*, const table*>> all = {
      {"square", &cfar::square_law::table()},
      {"linear", &cfar::linear_law::table()},
      {"log", &cfar::log_law::table()},
      {"identity", &cfar::identity_law::table()}};
  return all;
}

/// Every early decision of an OS pre-screen (Z exactly a table value) is the rule's own
/// decision for every level at or above `from[b]`, and one level lower would not do.
template <class Rule>
void check_os(const Rule& rule, const table& v, const std::string& what) {
  const d::order_prescreen p = d::make_order_prescreen(rule, v, 1);
  INFO(what);
  std::size_t early = 0;
  for (std::size_t b = 0; b < 256; ++b) {
    if (p.from[b] > 255) continue;
    ++early;
    for (std::size_t l = p.from[b]; l < 256; ++l) REQUIRE(rule.decide(v[b], v[l]) == p.state[b]);
    if (p.from[b] > 0) CHECK(rule.decide(v[b], v[p.from[b] - 1U]) != p.state[b]);
    if (p.uniform) CHECK(p.state[b] == p.uniform_state);
  }
  CHECK(early > 0);
}

}  // namespace

TEST_CASE("the shipped threshold rules are trusted as monotone, others are not") {
  static_assert(cfar::MonotoneRule<cfar::scaled_threshold::bound>);
  static_assert(cfar::MonotoneRule<cfar::affine_threshold::bound>);
  static_assert(!cfar::MonotoneRule<odd_rule>);
  CHECK(odd_rule{}.decide(5.0, 2.0) == cfar::cell_state::detected);  // (and it is not monotone)
  CHECK(odd_rule{}.decide(5.0, 3.0) == cfar::cell_state::clear);
  CHECK(odd_rule{}.decide(5.0, 4.0) == cfar::cell_state::detected);
}

TEST_CASE("OS pre-screen: early decisions equal the rule's for every level above the bound") {
  for (const auto& law : laws()) {
    const char* name = law.first;
    const table* v = law.second;
    for (const double t : {1000.0, 120.0, 10.0, 1.0, 0.5, 0.0, -3.0}) {
      const auto rule =
          cfar::scaled_threshold{t}.bind(cfar::square_law{}, cfar::fidelity::as_coded);
      check_os(rule, *v, std::string(name) + " T=" + std::to_string(t));
    }
    for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
      const auto rule = cfar::affine_threshold{12.5, 38.25}.bind(cfar::square_law{}, mode);
      check_os(rule, *v, std::string(name) + " affine");
    }
  }
  // the F2 preset's rule: one early state (clear) for every level, and strong CUTs only
  // become undecided far above the clutter (T = 1000 is 30 byte steps)
  const auto& sq = cfar::square_law::table();
  const auto p = d::make_order_prescreen(
      cfar::scaled_threshold{1000.0}.bind(cfar::square_law{}, cfar::fidelity::as_coded), sq, 1);
  CHECK(p.uniform);
  CHECK(p.uniform_state == cfar::cell_state::clear);
  // a CUT of level 100 is cleared by clutter from the first level whose S reaches it
  std::size_t first_clear = 0;
  while (sq[100] > 1000.0 * sq[first_clear]) ++first_clear;
  CHECK(p.from[100] == first_clear);
  CHECK(first_clear + 31 >= 100);  // about 30 byte steps below the CUT
  CHECK(first_clear + 29 <= 100);
  // as coded, BFAR-style skipping gives two early states: not uniform
  const auto pa = d::make_order_prescreen(
      cfar::affine_threshold{12.5, 38.25}.bind(cfar::square_law{}, cfar::fidelity::as_coded), sq,
      1);
  CHECK(!pa.uniform);
  CHECK(pa.state[10] == cfar::cell_state::skipped);
}

TEST_CASE("TM pre-screen is conservative for means of values above the bound, in any order") {
  std::mt19937 rng(17);
  for (const auto& law : laws()) {
    const char* name = law.first;
    const table& v = *law.second;
    for (const std::size_t m : {2U, 12U, 40U, 45U}) {
      for (const double t : {1050.0, 100.0, 1.0, 0.25}) {
        const auto rule = cfar::scaled_threshold{t}.bind(cfar::square_law{}, cfar::fidelity::paper);
        const d::order_prescreen p = d::make_order_prescreen(rule, v, m);
        INFO(name << " m=" << m << " T=" << t);
        std::size_t tried = 0;
        for (std::size_t b = 0; b < 256; b += 3) {
          if (p.from[b] > 255) continue;
          std::uniform_int_distribution<std::size_t> level(p.from[b], 255);
          std::vector<double> x(m);
          for (int trial = 0; trial < 20; ++trial) {
            // the lowest possible values (all at the bound), the highest, and random ones
            for (auto& xi : x) xi = v[trial == 0 ? p.from[b] : trial == 1 ? 255 : level(rng)];
            std::sort(x.begin(), x.end());
            const double ascending =
                std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(m);
            std::shuffle(x.begin(), x.end(), rng);
            const double shuffled =
                std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(m);
            REQUIRE(rule.decide(v[b], ascending) == p.state[b]);
            REQUIRE(rule.decide(v[b], shuffled) == p.state[b]);
            ++tried;
          }
        }
        CHECK(tried > 0);
      }
    }
  }
  // the margin matters: right at a tie an OS bound (no margin) would be one level too low
  const auto& sq = cfar::square_law::table();
  const auto rule = cfar::scaled_threshold{100.0}.bind(cfar::square_law{}, cfar::fidelity::paper);
  const auto os = d::make_order_prescreen(rule, sq, 1);
  const auto tm = d::make_order_prescreen(rule, sq, 12);
  for (std::size_t b = 0; b < 256; ++b) CHECK(tm.from[b] >= os.from[b]);
}

TEST_CASE("TM pre-screen on a share of the terms: conservative, and tight enough to be caught") {
  // `above` of the m values at or above the bound, the rest anywhere down to level 0
  std::mt19937 rng(29);
  const auto& sq = cfar::square_law::table();
  for (const std::size_t m : {12U, 40U}) {
    for (const std::size_t above : {1U, 5U, 13U}) {
      for (const double t : {1050.0, 100.0}) {
        const auto rule = cfar::scaled_threshold{t}.bind(cfar::square_law{}, cfar::fidelity::paper);
        const d::order_prescreen p = d::make_order_prescreen(rule, sq, m, above);
        const d::order_prescreen all = d::make_order_prescreen(rule, sq, m);
        INFO("m=" << m << " above=" << above << " T=" << t);
        std::size_t tried = 0;
        std::size_t broken = 0;  // the same values judged by the whole-mean table
        for (std::size_t b = 0; b < 256; b += 5) {
          if (p.from[b] > 255) continue;
          REQUIRE(p.from[b] >= all.from[b]);
          std::uniform_int_distribution<std::size_t> high(p.from[b], 255);
          std::uniform_int_distribution<std::size_t> any(0, 255);
          std::vector<double> x(m);
          for (int trial = 0; trial < 20; ++trial) {
            for (std::size_t i = 0; i < m; ++i) {
              const bool up = i < above;
              x[i] = sq[trial == 0 ? (up ? p.from[b] : 0) : up ? high(rng) : any(rng) % (b + 1)];
            }
            std::shuffle(x.begin(), x.end(), rng);
            const double z = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(m);
            REQUIRE(rule.decide(sq[b], z) == p.state[b]);
            ++tried;
            // a table that ignores the share (above = m) is wrong on the lowest of these
            if (trial == 0 && all.from[b] <= p.from[b] - 1 && p.from[b] >= 1) {
              for (std::size_t i = 0; i < m; ++i) x[i] = sq[i < above ? p.from[b] - 1 : 0];
              const double low = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(m);
              if (rule.decide(sq[b], low) != p.state[b]) ++broken;
            }
          }
        }
        CHECK(tried > 0);
        if (above < m) CHECK(broken > 0);  // the bound is as low as it can be, not loose
      }
    }
  }
}

TEST_CASE("screen_rank stays in the trimmed ranks and keeps first where a higher one cannot gain") {
  const auto& sq = cfar::square_law::table();
  CHECK(d::screen_rank(sq, 50, 51) == 50);  // OS: one rank
  for (const std::size_t first : {0U, 30U, 44U}) {
    for (const std::size_t terms : {2U, 12U, 40U, 100U}) {
      const std::size_t r = d::screen_rank(sq, first, first + terms);
      CHECK(r >= first);
      CHECK(r < first + terms);
    }
  }
  // on the identity table a share of the terms costs more levels than any rank gains
  CHECK(d::screen_rank(cfar::identity_law::table(), 30, 70) == 30);
}

TEST_CASE("tables with negative powers give a trimmed mean no early decisions") {
  table v{};
  for (std::size_t i = 0; i < 256; ++i) v[i] = static_cast<double>(i) - 100.0;
  const auto rule = cfar::scaled_threshold{2.0}.bind(cfar::identity_law{}, cfar::fidelity::paper);
  const auto tm = d::make_order_prescreen(rule, v, 12);
  CHECK(std::all_of(tm.from.begin(), tm.from.end(), [](std::uint16_t f) { return f == 256; }));
  // an order statistic is exactly a table value: early decisions stay valid
  check_os(rule, v, "negative table, OS");
}

TEST_CASE("max_of_16 equals the largest of its sixteen bytes") {
  std::mt19937 rng(23);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint8_t> x(16);  // exactly the bytes it may read
    for (auto& xi : x) xi = static_cast<std::uint8_t>(trial < 2 ? 255 * trial : byte(rng));
    REQUIRE(d::max_of_16(x.data()) == *std::max_element(x.begin(), x.end()));
  }
}

TEST_CASE("block_from is the running maximum of from (256 stays never)") {
  const auto& sq = cfar::square_law::table();
  for (const double t : {1050.0, 100.0, 1.0}) {
    const auto rule = cfar::scaled_threshold{t}.bind(cfar::square_law{}, cfar::fidelity::as_coded);
    for (const std::size_t m : {1U, 12U}) {
      const d::order_prescreen p = d::make_order_prescreen(rule, sq, m);
      for (std::size_t b = 0; b < 256; ++b)
        REQUIRE(p.block_from[b] == *std::max_element(p.from.begin(), p.from.begin() + b + 1));
    }
  }
  table neg{};
  for (std::size_t i = 0; i < 256; ++i) neg[i] = static_cast<double>(i) - 100.0;
  const auto none = d::make_order_prescreen(
      cfar::scaled_threshold{2.0}.bind(cfar::identity_law{}, cfar::fidelity::paper), neg, 12);
  CHECK(std::all_of(none.block_from.begin(), none.block_from.end(),
                    [](std::uint16_t f) { return f == 256; }));
}

namespace {

/// Blocks a block predicate decides although one of their CUTs would not be decided early:
/// its window (lag [j-g-n, j-g), lead (j+g, j+g+n]), sorted, has its rank `first` below
/// `from` of the CUT's level. Also counts the blocks decided.
template <class Pred>
std::pair<std::size_t, std::size_t> wrong_blocks(const d::order_prescreen& p,
                                                 const std::vector<std::uint8_t>& row,
                                                 std::size_t g, std::size_t n, std::size_t first,
                                                 Pred decided) {
  const std::size_t reach = g + n;
  std::size_t wrong = 0;
  std::size_t yes = 0;
  std::vector<std::uint8_t> w;
  for (std::size_t j0 = reach; j0 + d::prescreen_block + reach <= row.size(); ++j0) {
    if (!decided(p, row.data(), j0, reach, first)) continue;
    ++yes;
    for (std::size_t j = j0; j < j0 + d::prescreen_block; ++j) {
      w.assign(row.begin() + static_cast<std::ptrdiff_t>(j - reach),
               row.begin() + static_cast<std::ptrdiff_t>(j - g));
      w.insert(w.end(), row.begin() + static_cast<std::ptrdiff_t>(j + g + 1),
               row.begin() + static_cast<std::ptrdiff_t>(j + reach + 1));
      std::nth_element(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(first), w.end());
      if (w[first] < p.from[row[j]]) {
        ++wrong;
        break;
      }
    }
  }
  return {wrong, yes};
}

/// Rows built to sit on the block test's edge: a high floor, CUT levels whose `from` is
/// just above zero, and first-2 .. first+2 zero cells in one CUT's window, clustered or
/// scattered; plus plain random rows.
std::vector<std::vector<std::uint8_t>> edge_rows(std::size_t g, std::size_t n, std::size_t first,
                                                 std::mt19937& rng) {
  const std::size_t reach = g + n;
  std::vector<std::vector<std::uint8_t>> rows;
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> cut_level(31, 45);  // from = 1 .. 15 for T = 1050
  const std::size_t len = 2 * reach + 3 * d::prescreen_block;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<std::uint8_t> row(len, 200);
    if (trial % 6 == 5) {
      for (auto& x : row) x = static_cast<std::uint8_t>(byte(rng));
    } else {
      for (std::size_t j = reach; j < reach + 3 * d::prescreen_block; ++j)
        row[j] = static_cast<std::uint8_t>(trial % 2 == 0 ? cut_level(rng) : 31);
      const std::size_t around = first + static_cast<std::size_t>(trial % 5);
      const std::size_t zeros = std::min(around >= 2 ? around - 2 : 0, 2 * n);
      if (trial % 3 == 0) {
        // all inside the window of one CUT (not on it)
        const std::size_t j = reach + d::prescreen_block + static_cast<std::size_t>(trial) % 16;
        std::vector<std::size_t> cells;
        for (std::size_t i = j - reach; i < j - g; ++i) cells.push_back(i);
        for (std::size_t i = j + g + 1; i <= j + reach; ++i) cells.push_back(i);
        std::shuffle(cells.begin(), cells.end(), rng);
        for (std::size_t k = 0; k < zeros; ++k) row[cells[k]] = 0;
      } else {
        std::uniform_int_distribution<std::size_t> at(0, len - 1);
        const std::size_t start = at(rng) % (len - zeros);
        for (std::size_t k = 0; k < zeros; ++k) row[trial % 3 == 1 ? start + k : at(rng)] = 0;
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

TEST_CASE("block screen is conservative on edge rows, and a loosened one is caught") {
  const auto rule =
      cfar::scaled_threshold{1050.0}.bind(cfar::square_law{}, cfar::fidelity::as_coded);
  const auto& sq = cfar::square_law::table();
  std::mt19937 rng(29);
  const auto exact = [](const d::order_prescreen& p, const std::uint8_t* b, std::size_t j0,
                        std::size_t reach,
                        std::size_t first) { return d::block_decided(p, b, j0, reach, first); };
  const auto one_more = [](const d::order_prescreen& p, const std::uint8_t* b, std::size_t j0,
                           std::size_t reach, std::size_t first) {
    return d::block_decided(p, b, j0, reach, first + 1);
  };
  const auto first_cut_only = [](const d::order_prescreen& p, const std::uint8_t* b, std::size_t j0,
                                 std::size_t reach, std::size_t first) {
    const std::uint16_t need = p.block_from[b[j0]];
    return need <= 255 && d::count_below(b + j0 - reach, 2 * reach + d::prescreen_block,
                                         static_cast<std::uint8_t>(need)) <= first;
  };
  // (guard, cells per side, lowest rank): the TM/OS presets as coded and in paper fidelity,
  // and small windows
  struct shape {
    std::size_t g, n, first, terms;
  };
  for (const shape s : {shape{0, 50, 44, 12}, shape{0, 50, 50, 1}, shape{5, 50, 44, 12},
                        shape{5, 50, 49, 1}, shape{2, 8, 3, 10}, shape{0, 1, 0, 1}}) {
    INFO("g=" << s.g << " n=" << s.n << " first=" << s.first);
    const d::order_prescreen p = d::make_order_prescreen(rule, sq, s.terms);
    REQUIRE(p.uniform);
    std::size_t decided = 0;
    std::size_t caught_more = 0;
    std::size_t caught_first = 0;
    for (const auto& row : edge_rows(s.g, s.n, s.first, rng)) {
      const auto [wrong, yes] = wrong_blocks(p, row, s.g, s.n, s.first, exact);
      REQUIRE(wrong == 0);
      decided += yes;
      caught_more += wrong_blocks(p, row, s.g, s.n, s.first, one_more).first;
      caught_first += wrong_blocks(p, row, s.g, s.n, s.first, first_cut_only).first;
    }
    CHECK(decided > 0);  // the screen does decide blocks on these rows
    if (s.n > 1) {
      CHECK(caught_more > 0);   // counting one cell too many is wrong on some block
      CHECK(caught_first > 0);  // so is taking the first CUT's level for the block's
    }
  }
}

TEST_CASE(
    "the block screen carried along a row and the one-pass open_blocks answer as block_decided, "
    "block for block") {
  const auto rule =
      cfar::scaled_threshold{1050.0}.bind(cfar::square_law{}, cfar::fidelity::as_coded);
  const auto& sq = cfar::square_law::table();
  std::mt19937 rng(31);
  struct shape {
    std::size_t g, n, first, terms;
  };
  for (const shape s : {shape{0, 50, 44, 12}, shape{5, 50, 49, 1}, shape{2, 8, 3, 10}}) {
    INFO("g=" << s.g << " n=" << s.n << " first=" << s.first);
    const d::order_prescreen p = d::make_order_prescreen(rule, sq, s.terms);
    const d::block_levels levels = d::make_block_levels(p, s.first);
    const std::size_t reach = s.g + s.n;
    std::vector<std::vector<std::uint8_t>> rows = edge_rows(s.g, s.n, s.first, rng);
    // long rows whose level drifts slowly, so that the carried count is slid (the block's
    // level at or below the last one's) and recounted (above it) many times
    for (const int spread : {2, 6, 20}) {
      std::vector<std::uint8_t> row(2 * reach + 60 * d::prescreen_block);
      int level = 70;
      std::uniform_int_distribution<int> step(-1, 1);
      std::uniform_int_distribution<int> noise(-spread, spread);
      for (auto& x : row) {
        level = std::clamp(level + step(rng), 40, 120);
        x = static_cast<std::uint8_t>(std::clamp(level + noise(rng), 0, 255));
      }
      rows.push_back(std::move(row));
    }
    std::size_t yes = 0;
    std::size_t no = 0;
    d::block_screen screen;
    for (const auto& row : rows) {
      for (std::size_t start = reach; start < reach + d::prescreen_block; start += 5) {
        screen.restart();  // (the last row's count would be slid into this one)
        std::uint64_t open = 0;
        std::size_t count = 0;  // blocks from `start`, up to 64
        for (std::size_t j0 = start; j0 + d::prescreen_block + reach <= row.size();
             j0 += d::prescreen_block) {
          const bool expect = d::block_decided(p, row.data(), j0, reach, s.first);
          REQUIRE(screen.decided(p, row.data(), j0, reach, s.first) == expect);
          (expect ? yes : no) += 1;
          if (count < 64) open |= static_cast<std::uint64_t>(expect ? 0U : 1U) << count++;
        }
        for (const auto path :
             {radar_extract::detail::simd::path::best, radar_extract::detail::simd::path::scalar}) {
          // (with AVX2, spans over 32 bytes take its body, the others block_screen)
          REQUIRE(d::open_blocks(p, levels, row.data(), start, count, reach, path) == open);
          if (count > 1)  // an odd count ends on a single block
            REQUIRE(d::open_blocks(p, levels, row.data(), start, count - 1, reach, path) ==
                    (open & ((std::uint64_t{1} << (count - 1)) - 1)));
        }
      }
    }
    CHECK(yes > 0);
    CHECK(no > 0);
  }
}
