// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/block_sums.hpp>

TEST_CASE("block sums equal direct window sums and keep no residue of strong values") {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(1.0, 2.0);
  std::vector<double> x(1000);
  for (auto& v : x) v = u(rng);
  x[300] = 1e25;  // a strong return: a running sum would keep ~1e9 of residue after it
  std::vector<double> pre(x.size()), suf(x.size());
  const std::size_t n = 50;
  const radar_extract::cfar::detail::block_sums sums(x, 7, 990, n, pre, suf);
  for (std::size_t a = 7; a + n <= 990; ++a) {
    double direct = 0.0;
    for (std::size_t i = a; i < a + n; ++i) direct += x[i];
    REQUIRE(std::abs(sums.window(a) - direct) <= 1e-13 * direct);
  }
}

TEST_CASE("block sums of values and squares together equal direct sums") {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(1e3, 1e4);
  std::vector<double> x(700);
  for (auto& v : x) v = u(rng);
  x[200] = 1e20;
  std::vector<double> pre(x.size()), suf(x.size()), pre2(x.size()), suf2(x.size());
  const std::size_t n = 50;
  const radar_extract::cfar::detail::block_sums_and_squares sums(x, 0, 700, n, pre, suf, pre2,
                                                                 suf2);
  for (std::size_t a = 0; a + n <= 700; ++a) {
    double s = 0.0;
    double s2 = 0.0;
    for (std::size_t i = a; i < a + n; ++i) {
      s += x[i];
      s2 += x[i] * x[i];
    }
    REQUIRE(std::abs(sums.window(a) - s) <= 1e-13 * s);
    REQUIRE(std::abs(sums.window_sq(a) - s2) <= 1e-13 * s2);
  }
}
