// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>

#include <doctest/doctest.h>

#include <radar_extract/sim/sequence.hpp>

using namespace radar_extract;

namespace {
sim::sequence_spec small_spec() {
  sim::sequence_spec s;
  s.name = "t";
  s.seed = 5;
  s.city.blocks_x = 2;
  s.city.blocks_y = 2;
  s.drive.length_m = 40.0;
  s.sensor = sim::profile_f2();
  s.sensor.bin_count = 400;  // keep the test fast
  s.max_frames = 3;
  return s;
}
}  // namespace

TEST_CASE("sim sequence: streams scans with Boreas-style ground truth") {
  sim::sequence seq(small_spec());
  REQUIRE(seq.size() == 3);
  sim::simulated_scan s;
  std::size_t n = 0;
  std::int64_t last = 0;
  while (seq.next(s)) {
    CHECK(s.index == n);
    CHECK(s.scan.azimuth_count() == 400);
    CHECK(s.truth.azimuth_times_us.size() == 400);
    // The scan timestamp is azimuth floor(M/2)-1 and its pose the trajectory pose there.
    CHECK(s.truth.timestamp_us == s.truth.azimuth_times_us[199]);
    CHECK(s.scan.timestamp_us() == s.truth.timestamp_us);
    const se2 expect = seq.path().pose_at_us(s.truth.timestamp_us);
    CHECK(s.truth.pose.x == expect.x);
    CHECK(s.truth.azimuth_poses[0].x == seq.path().pose_at_us(s.truth.azimuth_times_us[0]).x);
    // Scans are contiguous revolutions of 250 ms.
    if (n > 0) CHECK(s.truth.timestamp_us - last == 250000);
    last = s.truth.timestamp_us;
    ++n;
  }
  CHECK(n == 3);
  CHECK_FALSE(seq.next(s));
  // Rewinding or re-creating reproduces the same bytes.
  sim::simulated_scan again;
  seq.rewind();
  REQUIRE(seq.next(again));
  sim::sequence fresh(small_spec());
  sim::simulated_scan first;
  fresh.render(0, first);
  CHECK(again.scan == first.scan);
  CHECK_THROWS_AS(fresh.render(3, first), input_error);
}

TEST_CASE("sim sequence: a user scene and trajectory") {
  sim::scene world;
  world.poles.push_back({{10, 0}, 0.1, 6.0});
  auto sensor = sim::profile_f1();
  sensor.bin_count = 300;
  sim::sequence seq(
      "mine", world,
      sim::trajectory({}, 1000, 0.01, std::vector<sim::body_velocity>(60, {1.0, 0.0})), sensor, 2);
  CHECK(seq.size() == 2);
  CHECK(seq.name() == "mine");
  sim::simulated_scan s;
  REQUIRE(seq.next(s));
  CHECK(s.scan.range_resolution() == 0.0596);
  CHECK(s.truth.velocity.forward_mps == 1.0);
}
