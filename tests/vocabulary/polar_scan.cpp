// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include <radar_extract/polar_scan.hpp>

using radar_extract::polar_scan;

TEST_CASE("polar_scan: rows, windows and ranges") {
  polar_scan<std::uint8_t> scan(4, 10, 0.05, -0.31);
  for (std::size_t a = 0; a < 4; ++a)
    for (std::size_t b = 0; b < 10; ++b) scan.at(a, b) = static_cast<std::uint8_t>(a * 10 + b);
  const auto v = scan.view();
  CHECK(v.azimuth_count == 4);
  CHECK(v.bin_count == 10);
  CHECK(v.row(2)[3] == 23);
  const auto window = v.row(1, 8, 20);  // clamped to the row
  REQUIRE(window.size() == 2);
  CHECK(window[0] == 18);
  CHECK(v.range_of_bin(10.0) == doctest::Approx(0.19));
  CHECK(v.bin_of_range(v.range_of_bin(7.5)) == doctest::Approx(7.5));
  CHECK(v.row(3, 12, 15).empty());
}

TEST_CASE("polar_scan: encoder angles are evenly spaced by default and follow the encoder") {
  polar_scan<float> scan(400, 3, 0.0432);
  CHECK(scan.encoders()[1] == 14);
  CHECK(scan.azimuths_rad()[1] == doctest::Approx(14 * 2 * std::numbers::pi / 5600));
  scan.set_azimuth(2, -0.01);
  CHECK(scan.encoders()[2] == 5591);
  CHECK(scan.azimuths_rad()[2] == doctest::Approx(-0.01));
}

TEST_CASE("polar_scan: validate names the broken invariant") {
  polar_scan<float> scan(3, 4, 0.05);
  scan.timestamps_us()[0] = 10;
  scan.timestamps_us()[1] = 20;
  scan.timestamps_us()[2] = 15;
  CHECK_THROWS_WITH_AS(validate(scan.view(), "x.png"),
                       "x.png: timestamps go backwards at azimuth 2", radar_extract::input_error);
  scan.timestamps_us()[2] = 30;
  CHECK_NOTHROW(validate(scan.view()));
  scan.at(1, 2) = std::nanf("");
  CHECK_THROWS_AS(validate(scan.view()), radar_extract::input_error);
  polar_scan<std::uint8_t> bad(2, 2, 0.0);
  CHECK_THROWS_AS(validate(bad.view()), radar_extract::input_error);
}
