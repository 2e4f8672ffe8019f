// SPDX-License-Identifier: BSD-3-Clause
#include "extractors/reference/cen2019.hpp"

#include <doctest/doctest.h>

#include <radar_extract/extractors/cen2019.hpp>

#include "extractors/reference/scans.hpp"

namespace rx = radar_extract;
using rx::extractors::cen2019;
using rx::extractors::fidelity;

TEST_CASE("cen2019 equals the reference port on random scans, both fidelities") {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto scan = rx::test::random_scan(30, 800, seed, 0.0596, -0.31);
    for (const auto mode : {fidelity::as_coded, fidelity::paper}) {
      for (const std::size_t l_max : {5U, 60U, 100000U}) {
        const cen2019 c{l_max, 101, 5, 2.0, 40.0, mode};
        const auto fast = rx::extract(c, scan.view());
        rx::test::check_same_points(fast, rx::test::reference::cen2019(scan.view(), c));
      }
    }
  }
}

TEST_CASE("cen2019 on float scans equals the reference") {
  const auto scan = rx::test::to_float(rx::test::random_scan(20, 500, 4), 2);
  const cen2019 c{80, 21, 2, 1.0, 25.0};
  const auto fast = rx::extract(c, scan.view());
  CHECK(fast.size() > 0);
  rx::test::check_same_points(fast, rx::test::reference::cen2019(scan.view(), c));
}

TEST_CASE("cen2019 guards the indices the authors leave unchecked") {
  // A window from column 0 (r_low - 1 = -1), one azimuth (no neighbours), a flat image.
  const auto scan = rx::test::random_scan(1, 50, 3, 1.0);
  const cen2019 c{1000, 1, 0, 0.0, 1000.0, fidelity::as_coded};
  rx::test::check_same_points(rx::extract(c, scan.view()),
                              rx::test::reference::cen2019(scan.view(), c));
  rx::polar_scan<std::uint8_t> flat(8, 64, 1.0);
  for (auto& v : flat.samples()) v = 77;
  CHECK(rx::extract(cen2019{100, 1, 0, 0.0, 1000.0}, flat.view()).empty());
}

TEST_CASE("cen2019 equals the reference on real Oxford scans (Table I parameters)") {
  const auto scans = rx::test::oxford_scans(rx::test::heavy_count() > 1 ? 2 : 1);
  for (const auto& scan : scans) {
    for (const std::size_t l_max : {400U, 300U}) {
      const cen2019 c{l_max};
      const auto fast = rx::extract(c, scan.view());
      CHECK(fast.size() > 50);
      rx::test::check_same_points(fast, rx::test::reference::cen2019(scan.view(), c));
    }
  }
}

TEST_CASE("cen2019 validates its parameters") {
  CHECK_THROWS_WITH_AS(cen2019{0}.validate(), doctest::Contains("cen2019.l_max"), rx::input_error);
}
