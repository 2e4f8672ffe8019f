// SPDX-License-Identifier: BSD-3-Clause
#include <doctest/doctest.h>

#include <radar_extract/cfar/range_gate.hpp>

namespace cfar = radar_extract::cfar;

TEST_CASE("as-coded columns follow the code's double/int arithmetic") {
  // extractors-as-coded.md §1.4: width 101, guard 5, res 0.04381 -> first 101, last 1771
  const auto s = cfar::as_coded_columns(2.0, 80.0, 0.04381, 3360, 56.0, 55.0);
  CHECK(s.first == 101);
  CHECK(s.last == 1772);  // exclusive: j = 1771 is the last CUT
  CHECK(1771 * 0.04381 == doctest::Approx(77.59).epsilon(1e-3));
  // an integral maxcol stops before it: maxr/res = 100 exactly
  CHECK(cfar::as_coded_columns(0.0, 100.0, 1.0, 1000, 0.0, 0.0).last == 100);
  // out of [0, cols] resets: mincol to 0, maxcol to cols
  const auto r = cfar::as_coded_columns(2000.0, 5000.0, 1.0, 300, 0.0, 0.0);
  CHECK(r.first == 0);
  CHECK(r.last == 300);
}

TEST_CASE("paper columns select bins whose range lies in the gate, offset included") {
  const auto s = cfar::range_columns(2.0, 3.0, 0.1, -0.31, 1000);
  CHECK(s.first == 24);  // 23 * 0.1 - 0.31 = 1.99 < 2; 24 -> 2.09
  CHECK(s.last == 34);   // 33 -> 2.99 <= 3; 34 -> 3.09
}

TEST_CASE("range_gate shifts by the window as coded and keeps windows inside the row") {
  const cfar::range_gate g{2.0, 80.0};
  const auto coded = g.columns(cfar::fidelity::as_coded, 0.04381, -0.31, 3360, 55);
  CHECK(coded.first == 101);
  CHECK(coded.last == 1772);
  const auto paper = g.columns(cfar::fidelity::paper, 0.04381, -0.31, 3360, 55);
  CHECK(paper.first == 56);   // ceil(2.31 / 0.04381) = 53, but the window needs 56
  CHECK(paper.last == 1834);  // floor(80.31 / 0.04381) + 1
  const auto clipped = cfar::range_gate{0.0, 1e9}.columns(cfar::fidelity::paper, 1.0, 0.0, 200, 55);
  CHECK(clipped.first == 56);
  CHECK(clipped.last == 145);
  CHECK(cfar::range_gate{}.columns(cfar::fidelity::paper, 1.0, 0.0, 100, 55).empty());
}
