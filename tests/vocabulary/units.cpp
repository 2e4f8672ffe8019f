// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>

#include <doctest/doctest.h>

#include <radar_extract/units.hpp>

namespace units = radar_extract::units;

TEST_CASE("units: the Navtech conventions") {
  CHECK(units::byte_to_normalised(255) == 1.0);
  CHECK(units::byte_to_db(60) == 30.0);
  CHECK(units::byte_to_linear_power(20) == doctest::Approx(10.0));
  CHECK(units::byte_to_square_law_power(20) == doctest::Approx(100.0));
  // Square law is the square of linear power (vtr3: P = W^2).
  CHECK(units::byte_to_square_law_power(77) ==
        doctest::Approx(std::pow(units::byte_to_linear_power(77), 2)));
  // BFAR's b = 19.125 dB is the code's z_s = 0.15: S = (10^(255 z_s / 20))^2.
  CHECK(units::db_to_square_law_power(19.125) ==
        doctest::Approx(std::pow(std::pow(10.0, 255 * 0.15 / 20), 2)));
}

TEST_CASE("units: tables agree with the functions and invert") {
  const auto& table = units::byte_lookup<units::domain::square_law_power>();
  for (int b = 0; b < 256; b += 17) {
    CHECK(table[static_cast<unsigned>(b)] == doctest::Approx(std::pow(10.0, b / 10.0)));
    for (auto d : {units::domain::raw, units::domain::normalised, units::domain::decibel,
                   units::domain::linear_power, units::domain::square_law_power}) {
      CHECK(units::to_byte_scale(d, units::convert(d, b)) == doctest::Approx(b));
    }
  }
  const auto f = units::make_byte_table<float>(units::domain::normalised);
  CHECK(static_cast<double>(f[51]) == doctest::Approx(0.2));
}
