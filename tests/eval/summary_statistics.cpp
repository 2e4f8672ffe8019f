// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/eval/summary_statistics.hpp>

namespace eval = radar_extract::eval;

TEST_CASE("summary_statistics: hand-computed values") {
  const std::vector<double> v{4, 1, 3, 2, 10};
  const auto s = eval::summarize(v);
  CHECK(s.count == 5);
  CHECK(s.mean == doctest::Approx(4.0));
  CHECK(s.median == doctest::Approx(3.0));
  CHECK(s.min == 1.0);
  CHECK(s.max == 10.0);
  // numpy.percentile([1,2,3,4,10], 95) = 4 + 0.8 * 6 = 8.8
  CHECK(s.p95 == doctest::Approx(8.8));
  CHECK(s.stddev == doctest::Approx(std::sqrt((9.0 + 4 + 1 + 0 + 36) / 5.0)));
  const std::vector<double> even{1, 2, 3, 4};
  CHECK(eval::summarize(even).median == doctest::Approx(2.5));
  CHECK(eval::summarize(std::vector<double>{}).count == 0);
  const std::vector<std::size_t> counts{100, 300, 200};
  CHECK(eval::summarize_counts(counts).mean == doctest::Approx(200.0));
}

TEST_CASE("summary_statistics: quantiles agree with a brute-force rank reference") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  std::vector<double> v(101);
  for (auto& x : v) x = u(rng);
  const auto s = eval::summarize(v);
  // With 101 values, q (n-1) is an integer for q = 0.5 and 0.95: ranks 50 and 95 exactly.
  std::size_t below_median = 0, below_p95 = 0;
  for (const double x : v) {
    below_median += x < s.median ? 1U : 0U;
    below_p95 += x < s.p95 ? 1U : 0U;
  }
  CHECK(below_median == 50);
  CHECK(below_p95 == 95);
}

TEST_CASE("summary_statistics: bad input") {
  const std::vector<double> v{1.0, std::numeric_limits<double>::quiet_NaN()};
  CHECK_THROWS_WITH_AS((void)eval::summarize(v), doctest::Contains("value 1"),
                       radar_extract::input_error);
  CHECK_THROWS_AS((void)eval::quantile_sorted(std::vector<double>{}, 0.5),
                  radar_extract::input_error);
  CHECK_THROWS_AS((void)eval::quantile_sorted(std::vector<double>{1.0}, 1.5),
                  radar_extract::input_error);
}
