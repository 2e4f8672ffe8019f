// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/minimum_selected_row.hpp>

#include "cfar/detail/switching_support.hpp"

namespace cfar = radar_extract::cfar;
namespace test = radar_extract::test;
namespace ref = radar_extract::test::as_coded;
namespace simd = radar_extract::detail::simd;

TEST_CASE("the two-window screen flags exactly the CUTs above the scaled sum (NaN included)") {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(0.0, 4.0);
  for (const std::size_t n : {0U, 1U, 7U, 8U, 9U, 31U, 64U, 67U, 515U, 1100U}) {
    std::vector<double> s1(n), p1(n), s2(n), p2(n), cut(n);
    for (std::size_t i = 0; i < n; ++i) {
      s1[i] = u(rng);
      p1[i] = u(rng);
      s2[i] = u(rng);
      p2[i] = u(rng);
      cut[i] = u(rng);
      if (i % 5 == 2) cut[i] = ((s1[i] + p1[i]) + (s2[i] + p2[i])) * 0.25;  // a tie: settled
      if (i % 11 == 4) cut[i] = std::numeric_limits<double>::quiet_NaN();   // never settled
    }
    for (const auto path : {simd::path::scalar, simd::path::vector, simd::path::best}) {
      std::vector<int> seen(n, 0);
      cfar::detail::flag_above_two_windows(
          s1.data(), p1.data(), s2.data(), p2.data(), cut.data(), 0.25, n,
          [&](std::size_t i) { ++seen[i]; }, path);
      for (std::size_t i = 0; i < n; ++i) {
        const bool above = !(cut[i] <= ((s1[i] + p1[i]) + (s2[i] + p2[i])) * 0.25);
        INFO("n " << n << " i " << i << " path " << static_cast<int>(path));
        CHECK(seen[i] == (above ? 1 : 0));
      }
    }
  }
}

TEST_CASE("MSCA's row decision settles exact ties as the per-cell definition does") {
  // Flat rows of byte x with isolated CUTs at x + 20: with T = 100 on the square law every
  // CUT ties its threshold in exact arithmetic, and rounding decides it either way; the
  // screen must leave all of them to the per-cell decision.
  const std::size_t rows = 236;
  radar_extract::polar_scan<std::uint8_t> scan(rows, 200, 0.0438, 0.0);
  for (std::size_t a = 0; a < rows; ++a) {
    scan.timestamps_us()[a] = static_cast<std::int64_t>(a);
    for (std::size_t j = 0; j < 200; ++j)
      scan.at(a, j) = static_cast<std::uint8_t>(a + (j % 40 == 20 ? 20 : 0));
  }
  const cfar::minimum_selected e{.m = 4};
  const cfar::reference_window w{1, 12};
  const cfar::range_gate gate{0.0, 100.0};
  const cfar::detector<cfar::minimum_selected> fast{
      .estimator = e, .threshold = {100.0}, .window = w, .gate = gate};
  const cfar::detector<test::switching::per_cell<cfar::minimum_selected>> slow{
      .estimator = {e}, .threshold = {100.0}, .window = w, .gate = gate};
  const radar_extract::point_cloud a = radar_extract::extract(fast, scan.view());
  const radar_extract::point_cloud b = radar_extract::extract(slow, scan.view());
  INFO("fast " << a.size() << " points, per cell " << b.size() << " of " << 5 * rows << " ties");
  CHECK(b.size() > 0);  // some ties are detected, some not
  CHECK(b.size() < 5 * rows);
  CHECK(test::cloud_mismatches(a, b) == 0);
}

TEST_CASE("MSCA row fast path equals the per-cell estimate for every CUT") {
#ifdef NDEBUG
  const std::size_t rows = 12;
#else
  const std::size_t rows = 2;
#endif
  const auto radar = test::radar_like_scan(rows, 700, 0.0438, 0.0, 51U);
  const auto uniform = test::uniform_scan(rows, 700, 0.0438, 52U);
  for (const std::size_t m : {1U, 8U, 10U, 49U}) {
    const cfar::minimum_selected msca{.m = m};
    INFO("m " << m);
    CHECK(test::switching::worst_row_error(msca, radar, cfar::fidelity::as_coded) <= 1e-12);
    CHECK(test::switching::worst_row_error(msca, uniform, cfar::fidelity::as_coded) <= 1e-12);
  }
  const cfar::minimum_selected small{.m = 3};
  CHECK(test::switching::worst_row_error(small, radar, cfar::fidelity::as_coded, {1, 7}) <= 1e-12);
}

TEST_CASE("MSCA presets equal the plain port of the authors' code on every real Oxford scan") {
  const auto& scans = test::switching::oxford_scans();
  if (scans.empty()) return;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    ref::params f1;
    f1.threshold = 100;
    f1.m = 8;
    ref::params f2;
    f2.threshold = 400;
    f2.m = 10;
    test::switching::check_against_reference(cfar::presets::msca(cfar::dataset::f1),
                                             ref::kind::msca, f1, scans[i],
                                             "MSCA F1 scan " + std::to_string(i));
    test::switching::check_against_reference(cfar::presets::msca(cfar::dataset::f2),
                                             ref::kind::msca, f2, scans[i],
                                             "MSCA F2 scan " + std::to_string(i));
  }
}

TEST_CASE("fast path and per-cell estimates give the same points for small windows") {
  test::switching::check_small_windows(cfar::minimum_selected{.m = 1}, 2);
}
