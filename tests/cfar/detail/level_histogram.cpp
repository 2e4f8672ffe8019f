// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/level_histogram.hpp>
#include <radar_extract/units.hpp>

namespace d = radar_extract::cfar::detail;

TEST_CASE("rank cursor and ranked_sum follow a sliding window exactly") {
  const auto& v = radar_extract::units::byte_lookup<radar_extract::units::domain::decibel>();
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> x(3000);
  for (auto& b : x) b = static_cast<std::uint8_t>(byte(rng) / 4 + (byte(rng) > 250 ? 150 : 0));
  const std::size_t n = 100;
  d::level_counts c{};
  d::rank_cursor<false> k;
  for (std::size_t i = 0; i < n; ++i) ++c[x[i]];
  k.reset(37);
  k.settle(c, v);
  for (std::size_t s = 1; s + n <= x.size(); ++s) {
    --c[x[s - 1]];
    k.on_remove(x[s - 1], v);
    ++c[x[s + n - 1]];
    k.on_add(x[s + n - 1], v);
    k.settle(c, v);
    std::vector<std::uint8_t> w(x.begin() + static_cast<std::ptrdiff_t>(s),
                                x.begin() + static_cast<std::ptrdiff_t>(s + n));
    std::sort(w.begin(), w.end());
    REQUIRE(k.level == w[37]);
    double expect = 0.0;
    for (std::size_t i = 37; i < 80; ++i) expect += v[w[i]];
    CHECK(d::ranked_sum(c, v, k.level, k.below, 37, 80) == expect);  // same bits, rank order
  }
}

TEST_CASE("settle_down keeps a lower bound of the rank's level, with or without room") {
  const auto& v = radar_extract::units::byte_lookup<radar_extract::units::domain::decibel>();
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(60.0, 6.0);
  std::vector<std::uint8_t> x(4000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double drift = 30.0 * static_cast<double>((i / 500) % 2);  // floor steps up and down
    x[i] = static_cast<std::uint8_t>(std::clamp(noise(rng) + drift, 0.0, 255.0));
  }
  const std::size_t n = 101;
  const std::size_t rank = 50;
  for (const bool room : {false, true}) {
    d::level_counts c{};
    d::rank_cursor<false> k;
    for (std::size_t i = 0; i < n; ++i) ++c[x[i]];
    k.reset(rank);
    k.settle(c, v);
    std::size_t moved_up = 0;
    for (std::size_t s = 1; s + n <= x.size(); ++s) {
      --c[x[s - 1]];
      k.on_remove(x[s - 1], v);
      ++c[x[s + n - 1]];
      k.on_add(x[s + n - 1], v);
      if (room) {
        k.settle_down_with_room(c, v);
      } else {
        k.settle_down(c, v);
      }
      std::vector<std::uint8_t> w(x.begin() + static_cast<std::ptrdiff_t>(s),
                                  x.begin() + static_cast<std::ptrdiff_t>(s + n));
      std::sort(w.begin(), w.end());
      REQUIRE(k.level <= w[rank]);  // a lower bound ...
      const auto below = static_cast<std::size_t>(
          std::count_if(w.begin(), w.end(), [&](std::uint8_t b) { return b < k.level; }));
      REQUIRE(k.below == below);  // ... with its count kept exact
      if (s % 97 == 0) {          // now and then settle exactly, as the exact path does
        const std::size_t before = k.level;
        k.settle(c, v);
        REQUIRE(k.level == w[rank]);
        moved_up += k.level > before ? 1U : 0U;
      }
    }
    CHECK(moved_up > 0);  // the bound really lags behind a rising floor
  }
}

TEST_CASE("add_levels and remove_levels count each byte of a run, as a plain loop does") {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> x(300);
  for (auto& b : x) b = static_cast<std::uint8_t>(byte(rng) % 3 == 0 ? 77 : byte(rng));  // repeats
  for (std::size_t from = 0; from < 9; ++from) {
    for (const std::size_t n : std::array<std::size_t, 11>{0, 1, 2, 3, 4, 5, 7, 8, 101, 116, 255}) {
      INFO("from=" << from << " n=" << n);
      d::level_counts c{};
      d::level_counts plain{};
      for (std::size_t i = 0; i < 40; ++i) {  // something already counted
        ++c[x[299 - i]];
        ++plain[x[299 - i]];
      }
      d::add_levels(c, x.data() + from, n);
      for (std::size_t i = from; i < from + n; ++i) ++plain[x[i]];
      REQUIRE(c == plain);
      const std::size_t part = n / 3;  // take back a sub-run
      d::remove_levels(c, x.data() + from + part, n - part);
      for (std::size_t i = from + part; i < from + n; ++i) --plain[x[i]];
      REQUIRE(c == plain);
      CHECK(std::accumulate(c.begin(), c.end(), std::size_t{0}) == 40 + part);
    }
  }
}
