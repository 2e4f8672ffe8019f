// SPDX-License-Identifier: BSD-3-Clause
#include <doctest/doctest.h>

#include <radar_extract/sim/sensor_profile.hpp>

using namespace radar_extract;

TEST_CASE("sim sensor_profile: presets mirror the datasets") {
  const auto f1 = sim::profile_f1(), f2 = sim::profile_f2(), ox = sim::profile_oxford();
  CHECK(f1.range_resolution_m == 0.0596);
  CHECK(f2.range_resolution_m == 0.04381);
  CHECK(ox.range_resolution_m == 0.0432);
  CHECK(f1.bin_count == 3360);
  CHECK(f2.bin_count == 3360);
  CHECK(ox.bin_count == 3768);
  CHECK(f1.range_offset_m == -0.31);
  CHECK(ox.range_offset_m == 0.0);
  // F2 has the higher noise floor at every range.
  for (double r : {3.0, 10.0, 40.0, 100.0}) {
    CHECK(f2.noise_level_byte(r) > f1.noise_level_byte(r));
    CHECK(sim::level_at(f2.clutter_floor, r) > sim::level_at(f1.clutter_floor, r));
  }
  // The paper's F1 BFAR static offset (0.15 = 38 bytes) sits above F1's thermal floor.
  for (double r : {3.0, 10.0, 40.0, 100.0}) CHECK(f1.noise_level_byte(r) < 38.0);
  CHECK(sim::profile_by_name("F1").name == "F1");
  CHECK_THROWS_WITH_AS((void)sim::profile_by_name("f3"), doctest::Contains("f3"), input_error);
  for (const auto& p : {f1, f2, ox}) CHECK_NOTHROW(sim::validate(p));
}

TEST_CASE("sim sensor_profile: noise floor interpolates linearly and is flat outside") {
  sim::sensor_profile p;
  p.noise_floor = {{10.0, 20.0}, {20.0, 10.0}};
  CHECK(p.noise_level_byte(0.0) == 20.0);
  CHECK(p.noise_level_byte(15.0) == doctest::Approx(15.0));
  CHECK(p.noise_level_byte(500.0) == 10.0);
}

TEST_CASE("sim sensor_profile: validate names the field") {
  auto p = sim::profile_f2();
  p.range_resolution_m = 0.0;
  CHECK_THROWS_WITH_AS(sim::validate(p), doctest::Contains("range_resolution_m"), input_error);
  p = sim::profile_f2();
  p.noise_floor = {{5.0, 1.0}, {4.0, 2.0}};
  CHECK_THROWS_WITH_AS(sim::validate(p), doctest::Contains("noise_floor[1]"), input_error);
  p = sim::profile_f2();
  p.interference_probability = 2.0;
  CHECK_THROWS_WITH_AS(sim::validate(p), doctest::Contains("interference_probability"),
                       input_error);
  p = sim::profile_f2();
  p.clutter_floor = {{5.0, 1.0}, {5.0, 2.0}};
  CHECK_THROWS_WITH_AS(sim::validate(p), doctest::Contains("clutter_floor[1]"), input_error);
  p = sim::profile_f2();
  p.vehicle_returns = {{10.0, 5.0, 2.0, 100.0}};
  CHECK_THROWS_WITH_AS(sim::validate(p), doctest::Contains("vehicle_returns[0]"), input_error);
  p = sim::profile_f2();
  p.saturation_byte = 300.0;
  CHECK_THROWS_WITH_AS(sim::validate(p), doctest::Contains("saturation_byte"), input_error);
}
