// SPDX-License-Identifier: BSD-3-Clause
#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/interference_switching_row.hpp>

#include "cfar/detail/switching_support.hpp"
#include "cfar/reference/paper.hpp"

namespace cfar = radar_extract::cfar;
namespace test = radar_extract::test;
namespace ref = radar_extract::test::as_coded;
namespace paper = radar_extract::test::paper;

TEST_CASE("IS row fast path equals the per-cell estimate for every CUT") {
#ifdef NDEBUG
  const std::size_t rows = 12;
  const std::size_t oxford_rows = 60;
#else
  const std::size_t rows = 2;
  const std::size_t oxford_rows = 3;
#endif
  const auto radar = test::radar_like_scan(rows, 700, 0.0438, 0.0, 31U);
  const auto uniform = test::uniform_scan(rows, 700, 0.0438, 32U);
  const auto& oxford = test::switching::oxford_scans();
  for (const double alpha : {0.003, 0.075, 0.3, 2.0}) {  // 2.0: no byte-shift form
    for (const std::size_t n_ti : {0U, 6U, 30U, 43U, 49U, 50U, 70U}) {
      const cfar::interference_switching is{.alpha = alpha, .n_ti = n_ti, .interferers = 6};
      INFO("alpha " << alpha << " n_ti " << n_ti);
      for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
        CHECK(test::switching::worst_row_error(is, radar, mode) <= 1e-12);
        CHECK(test::switching::worst_row_error(is, uniform, mode) <= 1e-12);
      }
      if (!oxford.empty() && (n_ti == 43 || n_ti == 6))
        CHECK(test::switching::worst_row_error(is, test::first_rows(oxford.front(), oxford_rows),
                                               cfar::fidelity::as_coded) <= 1e-12);
    }
    // paper fidelity: the switch on I (k = I + 1 of the comb bound), both readings of Z
    for (const std::size_t interferers : {0U, 1U, 6U, 20U, 49U}) {
      for (const bool literal : {true, false}) {
        const cfar::interference_switching is{
            .alpha = alpha, .interferers = interferers, .literal = literal};
        INFO("alpha " << alpha << " I " << interferers << " literal " << literal);
        CHECK(test::switching::worst_row_error(is, radar, cfar::fidelity::paper) <= 1e-12);
        CHECK(test::switching::worst_row_error(is, uniform, cfar::fidelity::paper) <= 1e-12);
        if (!oxford.empty() && interferers == 6)
          CHECK(test::switching::worst_row_error(is, test::first_rows(oxford.front(), oxford_rows),
                                                 cfar::fidelity::paper) <= 1e-12);
      }
    }
  }
  // a window whose halves do not split into whole combs (w = 13, k = 5)
  const cfar::interference_switching odd{.alpha = 0.01, .n_ti = 8, .interferers = 3};
  CHECK(test::switching::worst_row_error(odd, radar, cfar::fidelity::as_coded, {2, 13}) <= 1e-12);
  CHECK(test::switching::worst_row_error(odd, radar, cfar::fidelity::paper, {2, 13}) <= 1e-12);
}

TEST_CASE("IS presets equal the plain port of the authors' code on every real Oxford scan") {
  const auto& scans = test::switching::oxford_scans();
  if (scans.empty()) return;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    ref::params f1;
    f1.threshold = 15;
    f1.alpha = 0.075;
    ref::params f2;
    f2.threshold = 5;
    f2.alpha = 0.003;
    test::switching::check_against_reference(cfar::presets::is(cfar::dataset::f1), ref::kind::is,
                                             f1, scans[i], "IS F1 scan " + std::to_string(i));
    test::switching::check_against_reference(cfar::presets::is(cfar::dataset::f2), ref::kind::is,
                                             f2, scans[i], "IS F2 scan " + std::to_string(i));
  }
}

TEST_CASE("IS paper presets: every real Oxford scan's Z and the plain textbook's points") {
  const auto& scans = test::switching::oxford_scans();
  if (scans.empty()) return;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    for (const auto d : {cfar::dataset::f1, cfar::dataset::f2}) {
      auto fast = cfar::presets::is(d);
      fast.mode = cfar::fidelity::paper;
      INFO("IS paper F" << (d == cfar::dataset::f1 ? 1 : 2) << " scan " << i);
      // every scan's first 100 azimuths Z by Z; the textbook reference copies every window
      // (~0.3 s a scan): the points of the first and the last scan
      CHECK(test::switching::worst_row_error(fast.estimator, test::first_rows(scans[i], 100),
                                             cfar::fidelity::paper) <= 1e-12);
      if (i != 0 && i + 1 != scans.size()) continue;
      paper::params p;
      p.t = fast.threshold.scale;
      p.alpha = fast.estimator.alpha;
      p.interferers = fast.estimator.interferers;
      p.literal = fast.estimator.literal;
      const radar_extract::point_cloud a = radar_extract::extract(fast, scans[i].view());
      const radar_extract::point_cloud plain = paper::run(paper::kind::is, p, scans[i].view());
      INFO("fast " << a.size() << " points, reference " << plain.size());
      CHECK(plain.size() > 0);
      CHECK(test::cloud_mismatches(a, plain) == 0);
    }
  }
}

TEST_CASE("fast path and per-cell estimates give the same points for small windows") {
  test::switching::check_small_windows(
      cfar::interference_switching{.alpha = 0.05, .n_ti = 2, .interferers = 0}, 3);
}
