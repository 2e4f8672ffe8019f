// SPDX-License-Identifier: BSD-3-Clause
// VI's lower-bound pre-screen: conservative on adversarial CUTs (exact and one-ulp ties at the
// bound), a loosened bound is caught, the lazy sums of squares, and the detector with the
// screen equals per-cell estimates on odd samples (NaN, infinities, negatives, zeros).
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/vi_row.hpp>
#include <radar_extract/cfar/detector.hpp>
#include <radar_extract/cfar/identity_law.hpp>

#include "cfar/detail/switching_support.hpp"

namespace cfar = radar_extract::cfar;
namespace detail = radar_extract::cfar::detail;
namespace test = radar_extract::test;

namespace {

/// Rows of powers to screen: square-law powers of radar-like and uniform bytes, uniform
/// doubles with strong values (block sums and plain sums round differently) and constant
/// halves (every VI test on its tie).
std::vector<std::vector<double>> rows_for_screen() {
  std::vector<std::vector<double>> rows;
  const auto& table = cfar::square_law::table();
  for (const auto& scan :
       {test::radar_like_scan(3, 400, 0.0438, 0.0, 91U), test::uniform_scan(2, 400, 0.0438, 92U)})
    for (std::size_t a = 0; a < scan.azimuth_count(); ++a) {
      std::vector<double> r(scan.bin_count());
      for (std::size_t j = 0; j < r.size(); ++j) r[j] = table[scan.at(a, j)];
      rows.push_back(r);
    }
  std::mt19937 rng(93);
  std::uniform_real_distribution<double> u(1.0, 3.0);
  for (int k = 0; k < 3; ++k) {
    std::vector<double> r(400);
    for (auto& v : r) v = u(rng);
    if (k == 1) r[200] = 1e25;
    if (k == 2)
      for (std::size_t j = 0; j < r.size(); j += 37) r[j] = 0.0;
    rows.push_back(r);
  }
  std::vector<double> halves(400);
  for (std::size_t j = 0; j < halves.size(); ++j) halves[j] = j < 200 ? 0.1 : 0.3;
  rows.push_back(halves);
  return rows;
}

struct screen_case {
  double k_vi;
  double k_mr;
};

/// Runs vi_screen with `bound_scale` on every row, window and CUT set (the CUT's own power,
/// the exact threshold S(Z) (a tie: not detected), one ulp above it (detected), one ulp
/// below) and returns how many screened CUTs would be decided differently at the written z
/// than at the exact Z, or got a z above the exact Z.
template <class Rule>
std::size_t screen_errors(double margin_factor, const Rule& rule, std::size_t& screened) {
  constexpr bool affine = std::is_same_v<Rule, cfar::affine_threshold::bound>;
  const double offset = [&] {
    if constexpr (affine) {
      return rule.offset;
    } else {
      return 0.0;
    }
  }();
  std::size_t errors = 0;
  for (const auto& row : rows_for_screen()) {
    for (const cfar::reference_window win :
         {cfar::reference_window{0, 1}, cfar::reference_window{2, 7}, cfar::reference_window{5, 50},
          cfar::reference_window{1, 13}}) {
      const std::size_t g = win.guard;
      const std::size_t w = win.cells;
      const std::size_t first = g + w;
      const std::size_t last = row.size() - g - w;
      const std::size_t count = last - first;
      const std::size_t lo = first - g - w;
      const std::size_t hi = last + g + w;
      std::vector<double> suf(row.size() + 1), pre(row.size() + 1);
      detail::split_sums(row.data(), lo, hi, w, suf.data(), pre.data(), [](double x) { return x; });
      const double wd = static_cast<double>(w);
      const double bound_scale = (1.0 - margin_factor * detail::vi_screen_margin(w)) / wd;
      for (const screen_case sc : {screen_case{5.0, 1.5}, screen_case{1e-9, 1.5},
                                   screen_case{1e9, 1.0}, screen_case{2.5, 0.5}}) {
        const cfar::variability_index vi{.k_vi = sc.k_vi, .k_mr = sc.k_mr};
        for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
          std::vector<double> exact(count);
          for (std::size_t i = 0; i < count; ++i) {
            const std::size_t j = first + i;
            const std::span<const double> p(row);
            exact[i] = vi.estimate({p.subspan(j - g - w, w), p.subspan(j + g + 1, w), p[j], mode});
          }
          for (int variant = 0; variant < 4; ++variant) {
            std::vector<double> cut(count);
            for (std::size_t i = 0; i < count; ++i) {
              const double s = rule.level(exact[i]);
              constexpr double inf = std::numeric_limits<double>::infinity();
              cut[i] = variant == 0   ? row[first + i]
                       : variant == 1 ? s
                       : variant == 2 ? std::nextafter(s, inf)
                                      : std::nextafter(s, -inf);
            }
            std::vector<double> z(count);
            std::vector<std::uint64_t> need(count / 64 + 1);
            const detail::vi_screen_input in{.lag_suffix = suf.data() + lo,
                                             .lag_prefix = pre.data() + lo + w,
                                             .lead_suffix = suf.data() + first + g + 1,
                                             .lead_prefix = pre.data() + first + g + 1 + w,
                                             .cut = cut.data(),
                                             .count = count,
                                             .bound_scale = bound_scale,
                                             .scale = rule.scale,
                                             .offset = offset};
            detail::vi_screen<affine, true>(in, z.data(), need.data());
            for (std::size_t i = 0; i < count; ++i) {
              if ((need[i / 64] >> (i % 64)) & 1U) continue;
              ++screened;
              if (rule.decide(cut[i], z[i]) != rule.decide(cut[i], exact[i]) || z[i] > exact[i])
                ++errors;
            }
          }
        }
      }
    }
  }
  return errors;
}

}  // namespace

TEST_CASE("VI screen: a screened CUT is decided at the bound exactly as at the exact Z") {
  for (const double t : {0.0, 1.0, 3.0, 55.0, 2000.0}) {
    INFO("T " << t);
    std::size_t screened = 0;
    CHECK(screen_errors(1.0, cfar::scaled_threshold::bound{t}, screened) == 0);
    CHECK(screened > 0);
    for (const bool skip : {false, true}) {
      std::size_t s2 = 0;
      CHECK(screen_errors(1.0, cfar::affine_threshold::bound{t, 2.5, skip}, s2) == 0);
      CHECK(s2 > 0);
    }
  }
}

TEST_CASE("VI screen: a loosened bound is caught") {
  // a bound above the smaller half mean (margin of the wrong sign), or one without margin,
  // screens CUTs one ulp above the exact threshold: detected, but the bound says clear
  std::size_t screened = 0;
  CHECK(screen_errors(-1.0, cfar::scaled_threshold::bound{3.0}, screened) > 0);
  screened = 0;
  CHECK(screen_errors(-1.0, cfar::affine_threshold::bound{55.0, 2.5, true}, screened) > 0);
  screened = 0;
  CHECK(screen_errors(0.0, cfar::scaled_threshold::bound{3.0}, screened) > 0);
}

TEST_CASE("VI screen: infinite window sums are left to the exact path when checked") {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> sl{1.0, inf, 2.0, inf, 1.0};
  const std::vector<double> zero(5, 0.0);
  const std::vector<double> sr{inf, 1.0, 2.0, inf, 1.0};
  const std::vector<double> cut{0.0, 0.0, 0.0, 0.0, 5.0};
  std::vector<double> z(5);
  std::vector<std::uint64_t> need(1);
  const detail::vi_screen_input in{.lag_suffix = sl.data(),
                                   .lag_prefix = zero.data(),
                                   .lead_suffix = sr.data(),
                                   .lead_prefix = zero.data(),
                                   .cut = cut.data(),
                                   .count = 5,
                                   .bound_scale = 0.5,
                                   .scale = 2.0,
                                   .offset = 0.0};
  CHECK(detail::vi_screen<false, true>(in, z.data(), need.data()));
  // infinite sums (0, 1, 3) and a CUT above the bound (4: 5 > 2 * 0.5) are left
  CHECK(need[0] == 0b11011U);
  CHECK(z[2] == 1.0);
}

TEST_CASE("lazy sums of squares equal direct sums for every block layout") {
  std::mt19937 rng(94);
  std::uniform_real_distribution<double> u(1.0, 3.0);
  std::vector<double> x(600);
  for (auto& v : x) v = u(rng);
  x[250] = 1e20;
  for (const std::size_t n : {1U, 7U, 40U, 50U}) {
    for (const std::size_t lo : {0U, 3U}) {
      for (const std::size_t hi : {lo + 8 * n, lo + 9 * n + 1, lo + 5 * n - 1, std::size_t{600}}) {
        if (hi > x.size() || hi < lo + n) continue;
        std::vector<double> suf(x.size() + 1, -1.0), pre(x.size() + 1, -1.0);
        std::vector<std::uint8_t> done(x.size() + 1, 7);
        // windows asked in a scattered order: blocks are filled in any order
        std::vector<std::size_t> starts;
        for (std::size_t a = lo; a + n <= hi; ++a) starts.push_back(a);
        std::shuffle(starts.begin(), starts.end(), rng);
        detail::lazy_square_sums sq(x.data(), lo, hi, n, suf.data(), pre.data(), done.data());
        for (const std::size_t a : starts) {
          double direct = 0.0;
          for (std::size_t i = a; i < a + n; ++i) direct += x[i] * x[i];
          INFO("n " << n << " lo " << lo << " hi " << hi << " a " << a);
          REQUIRE(std::abs(sq.window(a) - direct) <= 1e-14 * direct);
        }
      }
    }
  }
}

TEST_CASE("range_of finds the extremes and any NaN") {
  std::vector<double> x(37);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::cos(static_cast<double>(i));
  for (std::size_t n = 1; n <= x.size(); ++n) {
    const auto r = detail::range_of(x.data(), n);
    CHECK(r.ok);
    CHECK(r.min == *std::min_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n)));
    CHECK(r.max == *std::max_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n)));
    for (const std::size_t at : {std::size_t{0}, n / 2, n - 1}) {
      auto y = x;
      y[at] = std::numeric_limits<double>::quiet_NaN();
      CHECK_FALSE(detail::range_of(y.data(), n).ok);
    }
  }
}

TEST_CASE("VI row with a rule: every decision taken from its z is the exact one") {
  // The detector's contract: away from a near tie (|CUT - S| <= 1e-10 relative, re-decided
  // on the cells), the decision at z must be the decision at the exact Z.
  const auto& table = cfar::square_law::table();
  std::vector<radar_extract::polar_scan<std::uint8_t>> scans{
      test::radar_like_scan(6, 700, 0.0438, 0.0, 95U), test::uniform_scan(4, 700, 0.0438, 96U)};
  const auto& oxford = test::switching::oxford_scans();
  if (!oxford.empty()) scans.push_back(test::first_rows(oxford.front(), 20));
  const cfar::reference_window w{5, 50};
  std::size_t screened = 0;
  for (const auto& scan : scans) {
    const std::size_t bins = scan.bin_count();
    const cfar::bin_span cuts{w.reach() + 1, bins - w.reach()};
    std::vector<double> power(bins);
    std::vector<double> z(cuts.size());
    for (const double t : {3.0, 400.0, 2000.0}) {
      const cfar::scaled_threshold::bound rule{t};
      for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
        const cfar::variability_index vi{.k_vi = 5.0, .k_mr = 1.5};
        for (std::size_t a = 0; a < scan.azimuth_count(); ++a) {
          const auto row = scan.view().row(a);
          for (std::size_t j = 0; j < bins; ++j) power[j] = table[row[j]];
          const cfar::row_context ctx{power, row, &table, cuts, w, mode};
          vi.estimate_row(ctx, z, rule);
          for (std::size_t j = cuts.first; j < cuts.last; ++j) {
            const std::span<const double> p(power);
            const double exact = vi.estimate({p.subspan(j - w.guard - w.cells, w.cells),
                                              p.subspan(j + w.guard + 1, w.cells), p[j], mode});
            const double zi = z[j - cuts.first];
            if (zi != exact) ++screened;
            const double s = rule.level(zi);
            if (std::abs(p[j] - s) <= 1e-10 * std::max(std::abs(p[j]), std::abs(s))) continue;
            INFO("T " << t << " row " << a << " bin " << j);
            REQUIRE(rule.decide(p[j], zi) == rule.decide(p[j], exact));
          }
        }
      }
    }
  }
  CHECK(screened > 0);  // the screen was exercised
}

namespace {

/// The detector with VI (fast path and screen) against per-cell estimates, for law L on
/// `scan`, scaled and affine rules.
template <class L>
void check_against_per_cell(const radar_extract::polar_scan<float>& scan) {
  const cfar::range_gate gate{0.0, 100.0};
  using per_cell = test::switching::per_cell<cfar::variability_index>;
  for (const double k_vi : {2.5, 1e-9}) {
    const cfar::variability_index vi{.k_vi = k_vi, .k_mr = 1.5};
    for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
      for (const double t : {0.0, 1.0, 3.0, -2.0}) {
        INFO("k_vi " << k_vi << " T " << t);
        const cfar::detector<cfar::variability_index, cfar::scaled_threshold, L> fast{
            .estimator = vi, .threshold = {t}, .window = {2, 10}, .gate = gate, .mode = mode};
        const cfar::detector<per_cell, cfar::scaled_threshold, L> slow{
            .estimator = {vi}, .threshold = {t}, .window = {2, 10}, .gate = gate, .mode = mode};
        const auto a = radar_extract::extract(fast, scan.view());
        CHECK(test::cloud_mismatches(a, radar_extract::extract(slow, scan.view())) == 0);
        if (t == 3.0) CHECK(a.size() > 0);
        const cfar::detector<cfar::variability_index, cfar::affine_threshold, L> fast_b{
            .estimator = vi, .threshold = {t, 20.0}, .window = {2, 10}, .gate = gate, .mode = mode};
        const cfar::detector<per_cell, cfar::affine_threshold, L> slow_b{.estimator = {vi},
                                                                         .threshold = {t, 20.0},
                                                                         .window = {2, 10},
                                                                         .gate = gate,
                                                                         .mode = mode};
        CHECK(test::cloud_mismatches(radar_extract::extract(fast_b, scan.view()),
                                     radar_extract::extract(slow_b, scan.view())) == 0);
      }
    }
  }
}

}  // namespace

TEST_CASE("VI detector with the screen equals per-cell estimates on odd samples") {
  // Rows with zeros, a zero stretch, a negative sample (identity law: no screen on that
  // row), huge samples: under the square law 10^300 (squares overflow), 10^308 (window sums
  // overflow) and 10^310 (an infinite power); T = 0 and T < 0 (no screen).
  auto scan = test::to_float(test::radar_like_scan(7, 300, 0.0438, 0.0, 97U));
  for (std::size_t j = 0; j < 300; ++j) {
    if (j % 5 == 0) scan.at(1, j) = 0.0F;
    if (j == 150) scan.at(2, j) = 3000.0F;
    if (j == 100 || j == 103) scan.at(3, j) = 3080.0F;
    if (j == 200) scan.at(4, j) = -scan.at(4, j);
    if (j > 120 && j < 180) scan.at(5, j) = 0.0F;
    if (j == 160) scan.at(6, j) = 3100.0F;
  }
  check_against_per_cell<cfar::identity_law>(scan);
  check_against_per_cell<cfar::square_law>(scan);
}

TEST_CASE("VI with the screen equals per-cell estimates on 8-bit scans for many rules") {
  const auto scan = test::radar_like_scan(8, 900, 0.0438, 0.0, 98U);
  const cfar::range_gate gate{0.0, 100.0};
  using per_cell = test::switching::per_cell<cfar::variability_index>;
  for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
    for (const double t : {2.0, 10.0, 55.0, 2000.0}) {
      const cfar::variability_index vi{.k_vi = 5.0, .k_mr = 1.5};
      const cfar::detector<cfar::variability_index> fast{
          .estimator = vi, .threshold = {t}, .window = {5, 50}, .gate = gate, .mode = mode};
      const cfar::detector<per_cell> slow{
          .estimator = {vi}, .threshold = {t}, .window = {5, 50}, .gate = gate, .mode = mode};
      INFO("T " << t);
      CHECK(test::cloud_mismatches(radar_extract::extract(fast, scan.view()),
                                   radar_extract::extract(slow, scan.view())) == 0);
      const cfar::detector<cfar::variability_index, cfar::affine_threshold> fast_b{
          .estimator = vi, .threshold = {t, 30.0}, .window = {5, 50}, .gate = gate, .mode = mode};
      const cfar::detector<per_cell, cfar::affine_threshold> slow_b{
          .estimator = {vi}, .threshold = {t, 30.0}, .window = {5, 50}, .gate = gate, .mode = mode};
      CHECK(test::cloud_mismatches(radar_extract::extract(fast_b, scan.view()),
                                   radar_extract::extract(slow_b, scan.view())) == 0);
    }
  }
}

TEST_CASE("VI row with a rule: CUTs one ulp around the exact threshold are decided exactly") {
  // (estimate_row with the rule and decide_row)
  // Adversarial CUTs: every (2 reach + 2)-th bin is set to the exact threshold S(Z) of its
  // own window (a tie), or one ulp above (detected) or below; with k_vi tiny both halves are
  // variable and Z is the smaller half mean, the screen's bound itself. A bound loosened by
  // 1e-9 (relative) screens the CUTs above as clear, away from any near tie: caught here.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(1.0, 3.0);
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::size_t tested = 0;
  for (const cfar::reference_window w : {cfar::reference_window{2, 10}, {5, 50}}) {
    const std::size_t reach = w.reach();
    for (const double k_vi : {1e-9, 5.0}) {
      const cfar::variability_index vi{.k_vi = k_vi, .k_mr = 1.5};
      for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
        for (const double t : {3.0, 2000.0}) {
          const cfar::scaled_threshold::bound rule{t};
          for (int variant = 0; variant < 3; ++variant) {
            std::vector<double> p(900);
            for (auto& v : p) v = u(rng);
            p[450] = 1e12;
            const cfar::bin_span cuts{reach + 1, p.size() - reach};
            const auto exact_at = [&](std::size_t j) {
              const std::span<const double> s(p);
              return vi.estimate({s.subspan(j - w.guard - w.cells, w.cells),
                                  s.subspan(j + w.guard + 1, w.cells), s[j], mode});
            };
            for (std::size_t j = cuts.first; j < cuts.last; j += 2 * reach + 2) {
              const double s = rule.level(exact_at(j));
              p[j] = variant == 0 ? s : std::nextafter(s, variant == 1 ? inf : -inf);
            }
            std::vector<double> z(cuts.size());
            const cfar::row_context ctx{p, {}, nullptr, cuts, w, mode};
            vi.estimate_row(ctx, z, rule);
            const auto near = [&](std::size_t j, double zi) {
              const double s = rule.level(zi);
              return std::abs(p[j] - s) <= 1e-10 * std::max(std::abs(p[j]), std::abs(s));
            };
            for (std::size_t j = cuts.first; j < cuts.last; ++j) {
              const double zi = z[j - cuts.first];
              if (near(j, zi)) continue;
              INFO("cells " << w.cells << " k_vi " << k_vi << " T " << t << " bin " << j);
              REQUIRE(rule.decide(p[j], zi) == rule.decide(p[j], exact_at(j)));
              ++tested;
            }
            // decide_row, with the detector's per-cell decision (near ties on the cells):
            // every state must be the exact one
            std::vector<cfar::cell_state> st(cuts.size(), cfar::cell_state::detected);
            REQUIRE(vi.decide_row(ctx, rule, std::span<cfar::cell_state>(st),
                                  [&](std::size_t i, double zi) {
                                    const std::size_t j = cuts.first + i;
                                    st[i] = rule.decide(p[j], near(j, zi) ? exact_at(j) : zi);
                                  }));
            for (std::size_t j = cuts.first; j < cuts.last; ++j) {
              INFO("decide_row: cells " << w.cells << " k_vi " << k_vi << " T " << t << " bin "
                                        << j);
              REQUIRE(st[j - cuts.first] == rule.decide(p[j], exact_at(j)));
            }
          }
        }
      }
    }
  }
  CHECK(tested > 0);
}

TEST_CASE("VI detector with the screen equals per-cell estimates on subnormal powers") {
  // The screen's bound holds by monotone rounding, not by a relative error bound, so it must
  // hold where products lose relative precision: square-law powers 10^-300 .. 10^-325
  // (subnormal, some 0), rows that step from normal to subnormal, a subnormal offset
  // (b = 10^-310), and T up to infinity (T*0 is NaN: such CUTs are not screened).
  auto scan = test::to_float(test::radar_like_scan(5, 300, 0.0438, 0.0, 101U));
  for (std::size_t j = 0; j < 300; ++j) {
    scan.at(0, j) = -3000.0F - static_cast<float>((j * 37) % 250);
    if (j < 150) scan.at(1, j) = -3100.0F;
    scan.at(2, j) = -3075.0F + static_cast<float>((j * 13) % 7);
    if (j % 40 == 7) scan.at(2, j) = -3050.0F;  // strong (still subnormal) returns
    if (j > 100 && j < 200) scan.at(3, j) = -3230.0F - static_cast<float>(j % 3) * 5.0F;
  }
  const cfar::range_gate gate{0.0, 100.0};
  using per_cell = test::switching::per_cell<cfar::variability_index>;
  std::size_t points = 0;
  for (const double k_vi : {2.5, 1e-9}) {
    const cfar::variability_index vi{.k_vi = k_vi, .k_mr = 1.5};
    for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
      for (const double t : {1.0, 3.0, 1e300, std::numeric_limits<double>::infinity()}) {
        INFO("k_vi " << k_vi << " T " << t);
        const cfar::detector<cfar::variability_index> fast{
            .estimator = vi, .threshold = {t}, .window = {2, 10}, .gate = gate, .mode = mode};
        const cfar::detector<per_cell> slow{
            .estimator = {vi}, .threshold = {t}, .window = {2, 10}, .gate = gate, .mode = mode};
        const auto a = radar_extract::extract(fast, scan.view());
        points += a.size();
        CHECK(test::cloud_mismatches(a, radar_extract::extract(slow, scan.view())) == 0);
        const cfar::detector<cfar::variability_index, cfar::affine_threshold> fast_b{
            .estimator = vi,
            .threshold = {t, -1550.0},
            .window = {2, 10},
            .gate = gate,
            .mode = mode};
        const cfar::detector<per_cell, cfar::affine_threshold> slow_b{.estimator = {vi},
                                                                      .threshold = {t, -1550.0},
                                                                      .window = {2, 10},
                                                                      .gate = gate,
                                                                      .mode = mode};
        CHECK(test::cloud_mismatches(radar_extract::extract(fast_b, scan.view()),
                                     radar_extract::extract(slow_b, scan.view())) == 0);
      }
    }
  }
  CHECK(points > 0);
}
