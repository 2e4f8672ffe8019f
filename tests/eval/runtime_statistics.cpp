// SPDX-License-Identifier: BSD-3-Clause
#include <chrono>
#include <thread>

#include <doctest/doctest.h>

#include <radar_extract/eval/runtime_statistics.hpp>

namespace eval = radar_extract::eval;

TEST_CASE("runtime_statistics: durations are recorded in milliseconds") {
  eval::runtime_statistics r;
  r.add(std::chrono::microseconds(1500));
  r.add(std::chrono::milliseconds(3));
  r.add_ms(4.5);
  const auto s = r.summary_ms();
  CHECK(s.count == 3);
  CHECK(s.mean == doctest::Approx(3.0));
  CHECK(s.median == doctest::Approx(3.0));
  CHECK(r.durations_ms()[0] == doctest::Approx(1.5));
}

TEST_CASE("runtime_statistics: time() records once and passes the result through") {
  eval::runtime_statistics r;
  const int v = r.time([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    return 42;
  });
  CHECK(v == 42);
  r.time([] {});
  REQUIRE(r.count() == 2);
  CHECK(r.durations_ms()[0] >= 2.0);  // a sleep is never shorter than asked
  CHECK(r.durations_ms()[1] >= 0.0);
  // an exception still records the duration
  CHECK_THROWS(r.time([]() -> int { throw 1; }));
  CHECK(r.count() == 3);
}
