// SPDX-License-Identifier: BSD-3-Clause
#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/vi_row.hpp>
#include <radar_extract/cfar/identity_law.hpp>

#include "cfar/detail/switching_support.hpp"

namespace cfar = radar_extract::cfar;
namespace test = radar_extract::test;
namespace ref = radar_extract::test::as_coded;

TEST_CASE("VI row fast path equals the per-cell estimate for every CUT") {
#ifdef NDEBUG
  const std::size_t rows = 12;
  const std::size_t oxford_rows = 30;
#else
  const std::size_t rows = 2;
  const std::size_t oxford_rows = 2;
#endif
  const auto radar = test::radar_like_scan(rows, 700, 0.0438, 0.0, 41U);
  const auto uniform = test::uniform_scan(rows, 700, 0.0438, 42U);
  const auto& oxford = test::switching::oxford_scans();
  for (const double k_vi : {1.5, 2.5, 5.0, 50.0}) {
    for (const double k_mr : {1.0, 1.5, 4.0}) {
      const cfar::variability_index vi{.k_vi = k_vi, .k_mr = k_mr};
      INFO("k_vi " << k_vi << " k_mr " << k_mr);
      for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
        CHECK(test::switching::worst_row_error(vi, radar, mode) <= 1e-12);
        CHECK(test::switching::worst_row_error(vi, uniform, mode) <= 1e-12);
        if (!oxford.empty())
          CHECK(test::switching::worst_row_error(vi, test::first_rows(oxford.front(), oxford_rows),
                                                 mode) <= 1e-12);
      }
    }
  }
  // constant rows: every test sits exactly on a value the fast path must not misjudge
  radar_extract::polar_scan<std::uint8_t> flat(2, 400, 0.0438, 0.0);
  for (std::size_t j = 0; j < 400; ++j) flat.at(0, j) = 0;
  for (std::size_t j = 0; j < 400; ++j)
    flat.at(1, j) = static_cast<std::uint8_t>(j < 200 ? 40 : 80);
  const cfar::variability_index tie{.k_vi = 2.0, .k_mr = 1.0};  // VI of a constant half = 2
  CHECK(test::switching::worst_row_error(tie, flat, cfar::fidelity::as_coded) <= 1e-12);
}

TEST_CASE("VI presets equal the plain port of the authors' code on every real Oxford scan") {
  const auto& scans = test::switching::oxford_scans();
  if (scans.empty()) return;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    ref::params f1;
    f1.threshold = 400;
    ref::params f2;
    f2.threshold = 2000;
    test::switching::check_against_reference(cfar::presets::vi(cfar::dataset::f1), ref::kind::vi,
                                             f1, scans[i], "VI F1 scan " + std::to_string(i));
    test::switching::check_against_reference(cfar::presets::vi(cfar::dataset::f2), ref::kind::vi,
                                             f2, scans[i], "VI F2 scan " + std::to_string(i));
  }
}

TEST_CASE("fast path and per-cell estimates give the same points for small windows") {
  test::switching::check_small_windows(cfar::variability_index{.k_vi = 2.5, .k_mr = 1.5}, 1);
}

TEST_CASE("VI on samples whose powers are not positive falls back to per-cell estimates") {
  // identity law on negated samples: negative window sums, where "MR < 1/K_MR or
  // MR > K_MR" is no longer "max > K_MR min"
  auto scan = test::to_float(test::radar_like_scan(2, 300, 0.0438, 0.0, 71U));
  for (std::size_t a = 0; a < 2; ++a)
    for (std::size_t j = 0; j < 300; ++j) scan.at(a, j) = -scan.at(a, j);
  const cfar::variability_index vi{.k_vi = 2.5, .k_mr = 1.5};
  const cfar::range_gate gate{0.0, 100.0};
  for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
    const cfar::detector<cfar::variability_index, cfar::scaled_threshold, cfar::identity_law> fast{
        .estimator = vi, .threshold = {1.0}, .window = {2, 10}, .gate = gate, .mode = mode};
    const cfar::detector<test::switching::per_cell<cfar::variability_index>, cfar::scaled_threshold,
                         cfar::identity_law>
        slow{.estimator = {vi}, .threshold = {1.0}, .window = {2, 10}, .gate = gate, .mode = mode};
    const auto a = radar_extract::extract(fast, scan.view());
    CHECK(a.size() > 0);
    CHECK(test::cloud_mismatches(a, radar_extract::extract(slow, scan.view())) == 0);
  }
}
