// SPDX-License-Identifier: BSD-3-Clause
#include "extractors/reference/cen2018.hpp"

#include <random>

#include <doctest/doctest.h>

#include <radar_extract/extractors/cen2018.hpp>

#include "extractors/reference/scans.hpp"

namespace rx = radar_extract;
using rx::extractors::cen2018;
using rx::extractors::fidelity;

TEST_CASE("cen2018 equals the reference port on random scans, both fidelities") {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto scan = rx::test::random_scan(20, 1200, seed, 0.0596, -0.31);
    for (const auto mode : {fidelity::as_coded, fidelity::paper}) {
      for (const double sigma : {6.0, 10.0, 2.5}) {
        const cen2018 c{sigma, 2.0 + 0.25 * seed, 2.0, 65.0, mode};
        const auto fast = rx::extract(c, scan.view());
        CHECK(fast.size() > 0);
        rx::test::check_same_points(fast, rx::test::reference::cen2018(scan.view(), c));
      }
    }
  }
}

TEST_CASE("cen2018 equals the reference on adversarial rows (extremes, spikes, steps)") {
  // Rows that stress the pre-screen's bound and the float blur's margin.
  rx::polar_scan<std::uint8_t> scan(9, 700, 0.1);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t j = 0; j < 700; ++j) {
    scan.at(0, j) = j % 2 == 0 ? 0 : 255;
    scan.at(1, j) = j % 41 == 0 ? 255 : 0;
    scan.at(2, j) = j % 59 == 0 ? 0 : 255;
    scan.at(3, j) = j < 350 ? 5 : 250;
    scan.at(4, j) = static_cast<std::uint8_t>((j * 255) / 700);
    scan.at(5, j) = 90;
    scan.at(6, j) = (j / 23) % 2 == 0 ? 255 : 30;
    scan.at(7, j) = static_cast<std::uint8_t>(byte(rng));
    scan.at(8, j) = static_cast<std::uint8_t>(j % 200 < 6 ? 240 : 40 + byte(rng) % 8);
  }
  for (const auto mode : {fidelity::as_coded, fidelity::paper}) {
    for (const double sigma : {2.5, 6.0, 10.0}) {
      for (const double zq : {0.5, 2.0, 3.5}) {
        const cen2018 c{sigma, zq, 1.0, 65.0, mode};
        const auto fast = rx::extract(c, scan.view());
        CHECK(fast.size() > 0);
        rx::test::check_same_points(fast, rx::test::reference::cen2018(scan.view(), c));
      }
    }
  }
}

TEST_CASE("cen2018 reuses its per-thread workspace: other scans in between change nothing") {
  const auto big = rx::test::random_scan(30, 1600, 31, 0.0432);
  const auto small = rx::test::random_scan(5, 150, 32, 0.5);
  const cen2018 c{10.0, 2.75};
  const auto first = rx::extract(c, big.view());
  CHECK(first.size() > 0);
  const cen2018 wide{3.0, 1.5, 0.0, 1000.0};
  rx::test::check_same_points(rx::extract(wide, small.view()),
                              rx::test::reference::cen2018(small.view(), wide));
  const auto again = rx::extract(c, big.view());
  rx::test::check_same_points(again, first, 0.0);
}

TEST_CASE("cen2018 on float scans equals the reference") {
  const auto scan = rx::test::to_float(rx::test::random_scan(12, 900, 3), 9);
  const cen2018 c{6.0, 2.0};
  const auto fast = rx::extract(c, scan.view());
  CHECK(fast.size() > 0);
  rx::test::check_same_points(fast, rx::test::reference::cen2018(scan.view(), c));
}

TEST_CASE("cen2018 reflects the kernel at the row ends") {
  // Window from bin 0: the blur reads across the border (REFLECT_101) without crashing.
  const auto scan = rx::test::random_scan(4, 120, 8, 0.5);
  const cen2018 c{10.0, 1.5, 0.0, 1000.0, fidelity::as_coded};
  rx::test::check_same_points(rx::extract(c, scan.view()),
                              rx::test::reference::cen2018(scan.view(), c));
}

TEST_CASE("cen2018 as coded drops the run still open at the window end; paper keeps it") {
  rx::polar_scan<std::uint8_t> scan(1, 400, 0.1);
  for (std::size_t j = 0; j < 400; ++j) scan.at(0, j) = static_cast<std::uint8_t>(40 + j % 7);
  for (std::size_t j = 180; j < 200; ++j) scan.at(0, j) = 230;  // runs into the gate end (20 m)
  const cen2018 coded{3.0, 2.0, 1.0, 20.0, fidelity::as_coded};
  const cen2018 paper{3.0, 2.0, 1.0, 20.0, fidelity::paper};
  const auto a = rx::extract(coded, scan.view());
  const auto b = rx::extract(paper, scan.view());
  CHECK(b.size() == a.size() + 1);
  REQUIRE(!b.empty());
  CHECK(b.points.back().range_m > 18.0);
}

TEST_CASE("cen2018 multipath removal drops a weaker copy of a nearer peak") {
  rx::polar_scan<std::uint8_t> scan(1, 1000, 0.1);
  for (std::size_t j = 0; j < 1000; ++j)
    scan.at(0, j) = static_cast<std::uint8_t>(50 + (j * 7) % 5);
  for (int d = -4; d <= 4; ++d) {
    scan.at(0, static_cast<std::size_t>(300 + d)) = static_cast<std::uint8_t>(220 - 8 * d * d);
    scan.at(0, static_cast<std::size_t>(600 + d)) = static_cast<std::uint8_t>(200 - 8 * d * d);
  }
  cen2018 c{2.0, 2.0, 1.0, 99.0, fidelity::as_coded};
  const auto with_copies = rx::extract(c, scan.view());
  c.remove_multipath = true;
  c.multipath_distance = 0.5;
  const auto filtered = rx::extract(c, scan.view());
  CHECK(with_copies.size() == 2);
  REQUIRE(filtered.size() == 1);
  CHECK(filtered[0].range_m == doctest::Approx(30.0).epsilon(0.01));
}

TEST_CASE("cen2018 equals the reference on real Oxford scans (Table I parameters)") {
  for (const auto& scan : rx::test::oxford_scans(rx::test::heavy_count())) {
    for (const auto& c : {cen2018{10.0, 2.75}, cen2018{6.0, 2.0}}) {
      const auto fast = rx::extract(c, scan.view());
      CHECK(fast.size() > 100);
      rx::test::check_same_points(fast, rx::test::reference::cen2018(scan.view(), c));
    }
  }
}

TEST_CASE("cen2018 validates its parameters") {
  CHECK_THROWS_WITH_AS(cen2018{0.0}.validate(), doctest::Contains("cen2018.sigma"),
                       rx::input_error);
  CHECK_THROWS_WITH_AS((cen2018{6.0, -1.0}.validate()), doctest::Contains("cen2018.zq"),
                       rx::input_error);
}
