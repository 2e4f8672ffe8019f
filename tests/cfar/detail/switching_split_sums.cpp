// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/switching_split_sums.hpp>

namespace detail = radar_extract::cfar::detail;

TEST_CASE("split sums equal direct window sums for every block layout") {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(1.0, 3.0);
  std::vector<double> x(600);
  for (auto& v : x) v = u(rng);
  x[250] = 1e25;  // a strong return: a running sum would keep ~1e9 of residue after it
  for (const std::size_t n : {1U, 7U, 40U, 50U}) {
    for (const std::size_t lo : {0U, 3U}) {
      // hi - lo a multiple of n (and of 4n), and not
      for (const std::size_t hi : {lo + 8 * n, lo + 9 * n + 1, lo + 5 * n - 1, std::size_t{600}}) {
        if (hi > x.size() || hi < lo + n) continue;
        std::vector<double> suf(x.size() + 1, -1.0), pre(x.size() + 1, -1.0);
        detail::split_sums(x.data(), lo, hi, n, suf.data(), pre.data(), [](double v) { return v; });
        for (std::size_t a = lo; a + n <= hi; ++a) {
          double direct = 0.0;
          for (std::size_t i = a; i < a + n; ++i) direct += x[i];
          INFO("n " << n << " lo " << lo << " hi " << hi << " a " << a);
          REQUIRE(std::abs((suf[a] + pre[a + n]) - direct) <= 1e-14 * direct);
        }
      }
    }
  }
}

TEST_CASE("split sums apply the value map (sums of squares)") {
  std::vector<double> x(230);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 1.0 + static_cast<double>(i % 17);
  x[100] = 1e20;
  std::vector<double> suf(x.size() + 1), pre(x.size() + 1);
  const std::size_t n = 50;
  detail::split_sums(x.data(), 0, x.size(), n, suf.data(), pre.data(),
                     [](double v) { return v * v; });
  for (std::size_t a = 0; a + n <= x.size(); ++a) {
    double direct = 0.0;
    for (std::size_t i = a; i < a + n; ++i) direct += x[i] * x[i];
    REQUIRE(std::abs((suf[a] + pre[a + n]) - direct) <= 1e-14 * direct);
  }
}
