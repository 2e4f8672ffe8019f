// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <set>

#include <doctest/doctest.h>

#include <radar_extract/sim/random.hpp>

using radar_extract::sim::hash_counters;
using radar_extract::sim::random_stream;

TEST_CASE("sim random: streams are pure functions of the seed") {
  random_stream a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    CHECK(x == b.next_u64());
    differs = differs || x != c.next_u64();
  }
  CHECK(differs);
  // Fixed value: the SplitMix64 reference output for seed 0 (first draw).
  random_stream z(0);
  CHECK(z.next_u64() == 0xE220A8397B1DCDAFULL);
}

TEST_CASE("sim random: skip(n) is n draws") {
  for (const std::uint64_t n : {0ULL, 1ULL, 7ULL, 1000ULL}) {
    random_stream drawn(99), skipped(99);
    for (std::uint64_t i = 0; i < n; ++i) static_cast<void>(drawn.next_u64());
    skipped.skip(n);
    CHECK(skipped.next_u64() == drawn.next_u64());
    CHECK(skipped.normal() == drawn.normal());
  }
}

TEST_CASE("sim random: counter hash separates its counters") {
  std::set<std::uint64_t> seen;
  for (std::uint64_t a = 0; a < 20; ++a)
    for (std::uint64_t b = 0; b < 20; ++b) seen.insert(hash_counters(7, a, b));
  CHECK(seen.size() == 400);
  CHECK(hash_counters(7, 1, 2) != hash_counters(7, 2, 1));
}

TEST_CASE("sim random: distribution moments") {
  random_stream r(5);
  const int n = 20000;
  double su = 0, se = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    CHECK((u >= 0.0 && u < 1.0));
    su += u;
    se += r.exponential();
    const double g = r.normal();
    sn += g;
    sn2 += g * g;
  }
  CHECK(su / n == doctest::Approx(0.5).epsilon(0.02));
  CHECK(se / n == doctest::Approx(1.0).epsilon(0.04));
  CHECK(std::abs(sn / n) < 0.03);
  CHECK(sn2 / n == doctest::Approx(1.0).epsilon(0.04));
}
