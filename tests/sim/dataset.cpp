// SPDX-License-Identifier: BSD-3-Clause
#include <doctest/doctest.h>

#include <radar_extract/sim/dataset.hpp>

using namespace radar_extract;

TEST_CASE("sim dataset: built-in datasets with a split") {
  for (const auto& name : sim::dataset_names()) {
    const auto d = sim::dataset(name);
    CHECK(d.name == name);
    CHECK_FALSE(d.of(sim::split::testing).empty());
  }
  const auto f1 = sim::dataset("sim-F1");
  const auto f2 = sim::dataset("sim-F2");
  CHECK(f1.sequences.size() == 6);
  CHECK(f1.of(sim::split::training).size() == 2);
  CHECK(f1.of(sim::split::testing).size() == 4);
  // The first testing sequence is the historical 1 km city drive (odometry targets).
  CHECK(f2.of(sim::split::testing).at(0).seed == 0xF2001);
  CHECK(f2.of(sim::split::testing).at(0).drive.length_m == 1000.0);
  CHECK(f2.of(sim::split::testing).at(0).city.blocks_x == sim::urban_parameters{}.blocks_x);
  // Every sequence is a different drive (seed), name and day.
  for (std::size_t i = 0; i < f2.sequences.size(); ++i)
    for (std::size_t j = i + 1; j < f2.sequences.size(); ++j) {
      CHECK(f2.sequences[i].spec.seed != f2.sequences[j].spec.seed);
      CHECK(f2.sequences[i].spec.name != f2.sequences[j].spec.name);
      CHECK(f2.sequences[i].spec.drive.start_us != f2.sequences[j].spec.drive.start_us);
    }
  // Winter has snow banks and less foliage than summer.
  const auto winter = f2.of(sim::split::testing).at(3).city;
  const auto summer = f2.of(sim::split::testing).at(1).city;
  CHECK(winter.snow_banks);
  CHECK_FALSE(summer.snow_banks);
  CHECK(winter.foliage_db < summer.foliage_db);
  // sim-F2's suburbs have the houses close to the street and more parked cars; sim-F1's keep
  // the deep front yards (the F1 study lost IS on the close-set streets), the same season.
  const auto f1_summer = f1.of(sim::split::testing).at(1).city;
  CHECK(summer.setback_max_m < f1_summer.setback_min_m);
  CHECK(summer.parked_car_probability > f1_summer.parked_car_probability);
  CHECK(summer.facade_reflectivity_db < f1_summer.facade_reflectivity_db);
  CHECK(f1_summer.setback_min_m == sim::suburban_parameters(sim::season::summer).setback_min_m);
  CHECK(summer.foliage_db == f1_summer.foliage_db);
  CHECK(f1.sequences[0].spec.sensor.range_resolution_m == 0.0596);
  CHECK(f2.sequences[0].spec.sensor.range_resolution_m == 0.04381);
  CHECK(f1.sequences[0].spec.drive.length_m == 1000.0);
  // Boreas firmware upgrade (2021-09-21): F1 before, F2 after, as in the real data.
  const std::int64_t upgrade_us = 1632182400LL * 1000000LL;
  for (const auto& s : f1.sequences) CHECK(s.spec.drive.start_us < upgrade_us);
  for (const auto& s : f2.sequences) CHECK(s.spec.drive.start_us > upgrade_us);
  CHECK(f1.sequences[1].spec.seed != f1.sequences[2].spec.seed);
  CHECK(f1.sequences[1].spec.name != f1.sequences[2].spec.name);
  CHECK_THROWS_WITH_AS((void)sim::dataset("sim-F3"), doctest::Contains("sim-F3"), input_error);
}
