// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <array>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/order_prescreen.hpp>
#include <radar_extract/cfar/detector_law.hpp>
#include <radar_extract/cfar/identity_law.hpp>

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
  static_assert(d::monotone_rule<cfar::scaled_threshold::bound>);
  static_assert(d::monotone_rule<cfar::affine_threshold::bound>);
  static_assert(!d::monotone_rule<odd_rule>);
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

TEST_CASE("tables with negative powers give a trimmed mean no early decisions") {
  table v{};
  for (std::size_t i = 0; i < 256; ++i) v[i] = static_cast<double>(i) - 100.0;
  const auto rule = cfar::scaled_threshold{2.0}.bind(cfar::identity_law{}, cfar::fidelity::paper);
  const auto tm = d::make_order_prescreen(rule, v, 12);
  CHECK(std::all_of(tm.from.begin(), tm.from.end(), [](std::uint16_t f) { return f == 256; }));
  // an order statistic is exactly a table value: early decisions stay valid
  check_os(rule, v, "negative table, OS");
}
