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
  CHECK(f1.sequences.size() == 3);
  CHECK(f1.of(sim::split::training).size() == 1);
  CHECK(f1.of(sim::split::testing).size() == 2);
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
