// SPDX-License-Identifier: BSD-3-Clause
#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/minimum_selected_row.hpp>

#include "cfar/detail/switching_support.hpp"

namespace cfar = radar_extract::cfar;
namespace test = radar_extract::test;
namespace ref = radar_extract::test::as_coded;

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
