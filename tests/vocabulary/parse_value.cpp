// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>

#include <doctest/doctest.h>

#include <radar_extract/parse_value.hpp>

namespace rx = radar_extract;

namespace {

/// The message of the input_error `f` throws (fails the test if it throws nothing).
template <class F>
std::string message_of(F f) {
  try {
    f();
  } catch (const rx::input_error& e) {
    return e.what();
  }
  FAIL("no input_error thrown");
  return {};
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("parse_value: reals read the whole text and agree with strtod") {
  // Independent reference: strtod on texts it reads completely.
  for (const char* t : {"0", "1", "-2.5", "4.32", "1e-3", "6.02214076e23", ".5", "5.", "-0",
                        "0.043200000000000002", "1E+2", "+3.25"}) {
    char* end = nullptr;
    const double ref = std::strtod(t, &end);
    REQUIRE(*end == '\0');
    CHECK(rx::parse_real(t, "x") == ref);
  }
  CHECK(rx::parse_real("0.25", "x", rx::positive) == 0.25);
}

TEST_CASE("parse_value: reals refuse trailing text, units, spaces and empty text") {
  const auto unit = message_of([] { (void)rx::parse_real("4.32cm", "io.range_resolution"); });
  CHECK(has(unit, "io.range_resolution: '4.32cm' is not a number: unexpected 'cm' after '4.32'"));
  for (const char* t : {"", " 1", "1 ", "abc", "1,5", "0x10", "--1", "++1", "1e", "-"})
    CHECK_THROWS_AS((void)rx::parse_real(t, "x"), rx::input_error);
  CHECK(has(message_of([] { (void)rx::parse_real("", "--tolerance", rx::non_negative); }),
            "--tolerance: empty value; expected a number >= 0"));
}

TEST_CASE("parse_value: NaN and infinities are refused unless the range gives NaN a meaning") {
  for (const char* t : {"nan", "NaN", "-nan", "inf", "-inf", "infinity"})
    CHECK(has(message_of([t] { (void)rx::parse_real(t, "--tolerance", rx::non_negative); }),
              "is out of range (allowed: a number >= 0)"));
  const rx::real_range optional_check{.min = 0.0, .nan_means = "no check"};
  CHECK(std::isnan(rx::parse_real("nan", "--expect-t", optional_check)));
  CHECK(has(rx::describe(optional_check), "or nan (no check)"));
  CHECK_THROWS_AS((void)rx::parse_real("inf", "--expect-t", optional_check), rx::input_error);
  // Values a double cannot hold are refused, not turned into inf or 0.
  CHECK(has(message_of([] { (void)rx::parse_real("1e400", "x"); }), "too large or too small"));
}

TEST_CASE("parse_value: ranges name their ends and open ends exclude") {
  const rx::real_range unit_open{.min = 0.0, .max = 1.0, .min_open = true, .max_open = true};
  CHECK(rx::parse_real("0.5", "--pfa", unit_open) == 0.5);
  for (const char* t : {"0", "1", "-1", "2"})
    CHECK(has(message_of([&] { (void)rx::parse_real(t, "--pfa", unit_open); }),
              std::string("--pfa: '") + t + "' is out of range (allowed: a number in (0, 1))"));
  CHECK(rx::describe(rx::real_range{.min = 0.0, .max = 1.0}) == "a number in [0, 1]");
  CHECK(rx::describe(rx::positive) == "a number > 0");
  CHECK(rx::describe(rx::real_range{.max = 3.0, .max_open = true}) == "a number < 3");
  CHECK(rx::describe(rx::any_finite) == "any finite number");
  CHECK(rx::parse_real("-5", "x", rx::real_range{.min = -5.0}) == -5.0);
}

TEST_CASE("parse_value: a hidden upper bound says it is an upper bound and why") {
  const rx::real_range radius{.min = 0.0, .max = 64.0, .max_reason = "the search is quadratic"};
  const auto m = message_of([&] { (void)rx::parse_real("1e9", "icp.initial_search_m", radius); });
  CHECK(
      has(m, "icp.initial_search_m: '1e9' is above the upper bound 64 (the search is quadratic)"));
  // Below the lower end it is an ordinary range error that still states the limit.
  CHECK(has(message_of([&] { (void)rx::parse_real("-1", "r", radius); }),
            "the upper bound 64 is a limit: the search is quadratic"));
}

TEST_CASE("parse_value: counts refuse negatives, fractions, exponents and overflow") {
  CHECK(rx::parse_count("0", "x") == 0);
  CHECK(rx::parse_count("18446744073709551615", "x") == std::numeric_limits<std::uint64_t>::max());
  CHECK(rx::parse_count("+7", "x") == 7);
  CHECK(has(message_of([] { (void)rx::parse_count("-1", "--step"); }),
            "--step: '-1' is negative (allowed: an integer >= 0)"));
  CHECK(has(message_of([] { (void)rx::parse_count("18446744073709551616", "x"); }), "too large"));
  for (const char* t : {"", "1.5", "1e3", " 3", "3 ", "0x1f", "three", "--1", "+"})
    CHECK_THROWS_AS((void)rx::parse_count(t, "x"), rx::input_error);
}

TEST_CASE("parse_value: count ranges, including int fields and named limits") {
  const rx::count_range steps{.min = 1, .max = rx::int_max};
  CHECK(rx::parse_count("2147483647", "icp.max_iterations", steps) == 2147483647U);
  CHECK(has(message_of([&] { (void)rx::parse_count("4294967297", "icp.max_iterations", steps); }),
            "'4294967297' is out of range (allowed: an integer in [1, 2147483647])"));
  CHECK(has(message_of([&] { (void)rx::parse_count("0", "--trials", steps); }),
            "'0' is out of range"));
  const rx::count_range frames{.max = 100000, .max_reason = "memory grows with it"};
  CHECK(has(message_of([&] { (void)rx::parse_count("100001", "sim.max_frames", frames); }),
            "'100001' is above the upper bound 100000 (memory grows with it)"));
}

TEST_CASE("parse_value: one boolean grammar") {
  for (const char* t : {"true", "1", "on", "yes"}) CHECK(rx::parse_bool(t, "b"));
  for (const char* t : {"false", "0", "off", "no"}) CHECK_FALSE(rx::parse_bool(t, "b"));
  for (const char* t : {"", "TRUE", "2", "y", "true "})
    CHECK(has(message_of([t] { (void)rx::parse_bool(t, "icp.bootstrap"); }),
              "icp.bootstrap: '" + std::string(t) + "' is not a boolean"));
}
