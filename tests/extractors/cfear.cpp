// SPDX-License-Identifier: BSD-3-Clause
#include "extractors/reference/cfear.hpp"

#include <cmath>

#include <doctest/doctest.h>

#include <radar_extract/extractors/cfear.hpp>

#include "extractors/reference/scans.hpp"

namespace rx = radar_extract;
using rx::extractors::cfear;
using rx::extractors::fidelity;

TEST_CASE("cfear as coded equals the reference port on random scans") {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto scan = rx::test::random_scan(60, 700, seed, 0.0596, -0.31);
    for (const double r : {0.5, 1.5}) {
      const cfear c{10 + seed, 0.3, r, 24.0, 2.0, 40.0};
      const auto fast = rx::extract(c, scan.view());
      CHECK(fast.size() > 0);
      rx::test::check_same_points(fast, rx::test::reference::cfear(scan.view(), c), 1e-6);
    }
  }
}

TEST_CASE("cfear on float scans equals the reference") {
  const auto scan = rx::test::to_float(rx::test::random_scan(40, 600, 7), 1);
  const cfear c{15, 0.3, 1.0};
  rx::test::check_same_points(rx::extract(c, scan.view()),
                              rx::test::reference::cfear(scan.view(), c), 1e-6);
}

TEST_CASE("cfear paper mode: clusters on one azimuth are rejected, timestamps interpolate") {
  rx::polar_scan<std::uint8_t> scan(8, 400, 0.05);
  for (std::size_t a = 0; a < 8; ++a) scan.timestamps_us()[a] = static_cast<std::int64_t>(a) * 1000;
  for (std::size_t j = 100; j < 110; ++j) scan.at(3, j) = 250;  // ten bins on one azimuth
  cfear c{20, 0.5, 1.0, 1.0, 0.0, 100.0, fidelity::paper};
  CHECK(rx::extract(c, scan.view()).empty());
  // Spread across azimuths 2..5 near the origin: points survive, times between the rows'.
  rx::polar_scan<std::uint8_t> wide(400, 100, 0.05);
  for (std::size_t a = 0; a < 400; ++a)
    wide.timestamps_us()[a] = static_cast<std::int64_t>(a) * 625;
  for (std::size_t a = 50; a < 60; ++a)
    for (std::size_t j = 40; j < 44; ++j) wide.at(a, j) = 250;
  c.r = 0.5;
  const auto pts = rx::extract(c, wide.view());
  REQUIRE(!pts.empty());
  for (const auto& p : pts) {
    CHECK(p.timestamp_us >= 50 * 625);
    CHECK(p.timestamp_us <= 60 * 625);
    CHECK(std::isfinite(p.range_m));
  }
}

TEST_CASE("cfear timestamp interpolation guards the last azimuth") {
  rx::polar_scan<std::uint8_t> scan(4, 10, 1.0);
  for (std::size_t a = 0; a < 4; ++a) scan.timestamps_us()[a] = static_cast<std::int64_t>(a) * 100;
  const auto [t_end, i_end] = cfear::interpolate_time(scan.view(), 6.2);
  CHECK(i_end == 3);
  CHECK(t_end == 300);
  const auto [t_mid, i_mid] = cfear::interpolate_time(scan.view(), 0.75 * 3.14159265358979);
  CHECK(i_mid == 1);
  CHECK(t_mid >= 149);  // the code truncates the interpolated double
  CHECK(t_mid <= 150);
}

TEST_CASE("cfear equals the reference on real Oxford scans (Table I parameters)") {
  const auto scans = rx::test::oxford_scans(rx::test::heavy_count() > 1 ? 2 : 1);
  for (const auto& scan : scans) {
    for (const double z_min : {0.35, 0.25}) {  // F2 and F1
      const cfear c{20, z_min, 0.5};
      const auto fast = rx::extract(c, scan.view());
      CHECK(fast.size() > 100);
      rx::test::check_same_points(fast, rx::test::reference::cfear(scan.view(), c), 1e-6);
    }
  }
}

TEST_CASE("cfear reuses its per-thread workspace: scans of other sizes in between change nothing") {
  const auto big = rx::test::random_scan(80, 900, 21, 0.0596, -0.31);
  const auto small = rx::test::random_scan(7, 200, 22, 0.2);
  const cfear c{12, 0.3, 0.8, 24.0, 2.0, 50.0};
  const auto first = rx::extract(c, big.view());
  CHECK(first.size() > 0);
  rx::test::check_same_points(rx::extract(c, small.view()),
                              rx::test::reference::cfear(small.view(), c), 1e-6);
  const auto again = rx::extract(c, big.view());
  rx::test::check_same_points(again, first, 0.0);
  rx::test::check_same_points(again, rx::test::reference::cfear(big.view(), c), 1e-6);
}

TEST_CASE("cfear with a radius far below the extent (buckets grown to bound the grid)") {
  // 1e-4 m buckets over ~100 m would be 1e12 cells: the bucket side grows, results do not change.
  const auto scan = rx::test::random_scan(30, 1500, 23, 0.0596);
  for (const double r : {1e-4, 0.05}) {
    const cfear c{25, 0.3, r};
    rx::test::check_same_points(rx::extract(c, scan.view()),
                                rx::test::reference::cfear(scan.view(), c), 1e-6);
  }
}

TEST_CASE("cfear validates its parameters") {
  CHECK_THROWS_WITH_AS((cfear{20, 0.35, 0.0}.validate()), doctest::Contains("cfear.r"),
                       rx::input_error);
  CHECK_THROWS_WITH_AS(cfear{0}.validate(), doctest::Contains("cfear.k"), rx::input_error);
}
