// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include <radar_extract/sim/radar_simulator.hpp>

using namespace radar_extract;

namespace {

// A small, clean sensor: no speckle, no artefacts, low noise, so geometry is easy to check.
sim::sensor_profile clean_profile() {
  auto p = sim::profile_oxford();
  p.bin_count = 1200;
  p.range_resolution_m = 0.05;
  p.speckle = false;
  p.interference_probability = 0.0;
  p.azimuth_smear_db = -200.0;
  p.range_tail_db = -200.0;
  p.ghost_threshold_byte = 255.0;
  p.noise_floor = {{0.0, 6.0}};
  p.vehicle_returns.clear();
  return p;
}

sim::trajectory still(double heading = 0.0) {
  return sim::trajectory({0, 0, heading}, 0, 0.01, std::vector<sim::body_velocity>(200, {0, 0}));
}

struct peak {
  std::size_t azimuth = 0, bin = 0;
  std::uint8_t value = 0;
};

peak brightest(const polar_scan<std::uint8_t>& s, std::size_t first_bin = 0,
               std::size_t last_bin = 100000) {
  peak p;
  for (std::size_t a = 0; a < s.azimuth_count(); ++a)
    for (std::size_t j = first_bin; j < std::min(last_bin, s.bin_count()); ++j)
      if (s.at(a, j) > p.value) p = {a, j, s.at(a, j)};
  return p;
}

double angle_distance(double a, double b) { return std::abs(wrap_angle(a - b)); }

}  // namespace

TEST_CASE("sim radar_simulator: a pole shows up at its range bin and azimuth") {
  sim::scene world;
  world.poles.push_back({{20.0, 0.0}, 0.1, 6.0});
  world.poles.push_back({{0.0, 35.0}, 0.1, 6.0});
  sim::radar_simulator sim(world, clean_profile(), 1);
  polar_scan<std::uint8_t> scan;
  sim.simulate(still(), 0, 0, scan);
  CHECK_NOTHROW(validate(scan.view()));
  const peak near = brightest(scan, 0, 500);
  CHECK(near.value > 60);
  CHECK(static_cast<double>(near.bin) == doctest::Approx(20.0 / 0.05).epsilon(0.005));
  CHECK(angle_distance(scan.azimuths_rad()[near.azimuth], 0.0) < 0.02);
  const peak far = brightest(scan, 500, 1200);
  CHECK(static_cast<double>(far.bin) == doctest::Approx(35.0 / 0.05).epsilon(0.005));
  CHECK(angle_distance(scan.azimuths_rad()[far.azimuth], std::numbers::pi / 2) < 0.02);
  // Away from the targets only noise (the floor mean is byte 6).
  CHECK(scan.at(100, 300) < 40);
  // A heading of 90 degrees rotates everything by -90 degrees in the sensor frame.
  sim.simulate(still(std::numbers::pi / 2), 0, 0, scan);
  const peak turned = brightest(scan, 0, 500);
  CHECK(angle_distance(scan.azimuths_rad()[turned.azimuth], -std::numbers::pi / 2) < 0.02);
}

TEST_CASE("sim radar_simulator: nearer walls occlude what is behind them") {
  sim::scene open, blocked;
  open.poles.push_back({{20.0, 0.0}, 0.1, 6.0});
  blocked = open;
  blocked.walls.push_back({{10.0, -3.0}, {10.0, 3.0}, -30.0, 0.0});
  polar_scan<std::uint8_t> a, b;
  sim::radar_simulator(open, clean_profile(), 1).simulate(still(), 0, 0, a);
  sim::radar_simulator(blocked, clean_profile(), 1).simulate(still(), 0, 0, b);
  const peak pa = brightest(a, 300, 500);
  const peak pb = brightest(b, 300, 500);
  CHECK(pa.value > 60);
  CHECK(pb.value < 40);
  // A non-occluding wall (a kerb) lets it through.
  blocked.walls.back().occludes = false;
  sim::radar_simulator(blocked, clean_profile(), 1).simulate(still(), 0, 0, b);
  CHECK(brightest(b, 300, 500).value == doctest::Approx(pa.value).epsilon(0.05));
}

TEST_CASE("sim radar_simulator: each azimuth sees the scene from its own pose") {
  // Driving at 10 m/s along +x: the pole ahead is seen at t = 0 (azimuth 0), the pole behind
  // half a turn later, when the sensor has moved 1.25 m away from it.
  sim::scene world;
  world.poles.push_back({{40.0, 0.0}, 0.1, 6.0});
  world.poles.push_back({{-40.0, 0.0}, 0.1, 6.0});
  const sim::trajectory drive({0, 0, 0}, 0, 0.01, std::vector<sim::body_velocity>(100, {10.0, 0}));
  sim::radar_simulator sim(world, clean_profile(), 1);
  polar_scan<std::uint8_t> scan;
  sim.simulate(drive, 0, 0, scan);
  // Rows around azimuth 0 (row 0 and the last rows) and around pi (row 200).
  peak ahead, behind;
  for (std::size_t a = 0; a < scan.azimuth_count(); ++a) {
    for (std::size_t j = 0; j < scan.bin_count(); ++j) {
      const bool is_ahead = angle_distance(scan.azimuths_rad()[a], 0.0) < 0.05;
      peak& p = is_ahead ? ahead : behind;
      if (scan.at(a, j) > p.value) p = {a, j, scan.at(a, j)};
    }
  }
  const double t_ahead = static_cast<double>(scan.timestamps_us()[ahead.azimuth]) * 1e-6;
  const double t_behind = static_cast<double>(scan.timestamps_us()[behind.azimuth]) * 1e-6;
  // Range from the pose at that azimuth's time, not from one pose for the whole scan.
  const double expect_ahead = 40.0 - 10.0 * (t_ahead > 0.2 ? t_ahead - 0.25 : t_ahead);
  CHECK(static_cast<double>(behind.bin) * 0.05 ==
        doctest::Approx(40.0 + 10.0 * t_behind).epsilon(0.003));
  CHECK(std::abs(static_cast<double>(behind.bin) * 0.05 - 40.0) > 1.0);
  if (t_ahead < 0.2)
    CHECK(static_cast<double>(ahead.bin) * 0.05 == doctest::Approx(expect_ahead).epsilon(0.003));
}

TEST_CASE("sim radar_simulator: same seed same bytes; other seed other bytes") {
  sim::scene world;
  world.walls.push_back({{5.0, -10.0}, {5.0, 10.0}, 0.0, 0.05});
  world.clusters.push_back({{-8.0, 4.0}, 2.0, 20, -10.0, 3});
  auto p = sim::profile_f2();
  p.bin_count = 600;
  polar_scan<std::uint8_t> a, b, c;
  sim::radar_simulator(world, p, 9).simulate(still(), 5000, 3, a);
  sim::radar_simulator(world, p, 9).simulate(still(), 5000, 3, b);
  sim::radar_simulator(world, p, 10).simulate(still(), 5000, 3, c);
  CHECK(a == b);
  CHECK_FALSE(a == c);
  CHECK(a.timestamp_us() == a.timestamps_us()[199]);
  CHECK(a.range_offset() == -0.31);
}

TEST_CASE("sim radar_simulator: uneven encoders, Doppler shift and ghosts") {
  auto p = clean_profile();
  p.encoder_wobble_counts = 2.0;
  sim::scene world;
  world.poles.push_back({{30.0, 0.0}, 0.1, 6.0});
  sim::radar_simulator wobbly(world, p, 1);
  bool uneven = false;
  for (std::size_t a = 1; a < 400; ++a) {
    const int d = wobbly.encoder_of(a) - wobbly.encoder_of(a - 1);
    CHECK(d > 0);
    uneven = uneven || d != 14;
  }
  CHECK(uneven);
  // Doppler: moving towards the pole at 10 m/s with beta = 0.05 s shifts it 0.5 m outwards.
  const sim::trajectory drive({0, 0, 0}, 0, 0.01, std::vector<sim::body_velocity>(100, {10.0, 0}));
  p.encoder_wobble_counts = 0.0;
  polar_scan<std::uint8_t> plain, shifted;
  sim::radar_simulator(world, p, 1).simulate(drive, 0, 0, plain);
  p.doppler_beta_s = 0.05;
  sim::radar_simulator(world, p, 1).simulate(drive, 0, 0, shifted);
  const auto row0 = [](const polar_scan<std::uint8_t>& s) {
    std::size_t best = 0;
    for (std::size_t j = 0; j < s.bin_count(); ++j)
      if (s.at(0, j) > s.at(0, best)) best = j;
    return static_cast<long>(best);
  };
  CHECK(row0(shifted) - row0(plain) == doctest::Approx(10).epsilon(0.11));
  // Ghost: a strong return casts a copy at twice the range.
  p.doppler_beta_s = 0.0;
  p.ghost_threshold_byte = 40.0;
  p.ghost_attenuation_db = 10.0;
  sim::scene near;
  near.poles.push_back({{20.0, 0.0}, 0.1, 6.0});
  polar_scan<std::uint8_t> ghosted, clean;
  sim::radar_simulator(near, p, 1).simulate(still(), 0, 0, ghosted);
  p.ghost_threshold_byte = 255.0;
  sim::radar_simulator(near, p, 1).simulate(still(), 0, 0, clean);
  CHECK(brightest(ghosted, 780, 820).value > 40);
  CHECK(brightest(clean, 780, 820).value < 40);
}

TEST_CASE("sim radar_simulator: interference lines saturate whole azimuths") {
  auto p = clean_profile();
  p.interference_probability = 1.0;
  p.interference_min_byte = 100.0;
  p.interference_max_byte = 100.0;
  polar_scan<std::uint8_t> s;
  sim::radar_simulator(sim::scene{}, p, 1).simulate(still(), 0, 0, s);
  std::size_t high = 0;
  for (std::size_t j = 0; j < s.bin_count(); ++j) high += s.at(7, j) > 90 ? 1U : 0U;
  CHECK(high > s.bin_count() / 2);
}

TEST_CASE("sim radar_simulator: moving traffic never overlaps the ego vehicle") {
  // A car driving back and forth through the sensor's position, and a parked one at 30 m.
  sim::scene world;
  sim::box through;
  through.centre = {-10.0, 0.0};
  through.travel = {20.0, 0.0};
  through.speed_mps = 10.0;
  world.boxes.push_back(through);
  sim::box parked;
  parked.centre = {0.0, 30.0};
  world.boxes.push_back(parked);
  sim::radar_simulator sim(world, clean_profile(), 3);
  polar_scan<std::uint8_t> scan;
  // At t = 1 s the moving car is centred on the sensor: it is left out, the parked one stays.
  sim.simulate(still(), 875'000, 0, scan);
  const peak near = brightest(scan, 0, static_cast<std::size_t>(8.0 / 0.05));
  const peak far = brightest(scan, static_cast<std::size_t>(25.0 / 0.05));
  CHECK(near.value < 60);
  CHECK(far.value > 60);
  // At mid-scan t = 0.125 s its centre is 8.75 m away (walls at 6.45-11 m): it shows up.
  sim.simulate(still(), 0, 1, scan);
  const peak seen =
      brightest(scan, static_cast<std::size_t>(5.0 / 0.05), static_cast<std::size_t>(12.0 / 0.05));
  CHECK(seen.value > 60);
}

TEST_CASE("sim radar_simulator: traffic moves between the azimuths of one sweep") {
  // Two cars driving radially away at 20 m/s, one seen at +90 degrees (azimuth 100, 62.5 ms
  // into the sweep), one at -90 degrees (azimuth 300, 187.5 ms). Each azimuth must see its
  // car where it is at that azimuth's time, not where it is at mid-scan (124.4 ms): the near
  // faces are then 1.24 m closer and farther than at mid-scan (25 bins of 0.05 m).
  sim::scene world;
  const auto car = [](double side) {
    sim::box b;
    b.centre = {0.0, 20.0 * side};
    b.heading_rad = std::numbers::pi / 2;
    b.travel = {0.0, 40.0 * side};
    b.speed_mps = 20.0;
    return b;
  };
  world.boxes.push_back(car(1.0));
  world.boxes.push_back(car(-1.0));
  auto profile = clean_profile();
  sim::radar_simulator sim(world, profile, 5);
  polar_scan<std::uint8_t> scan;
  sim.simulate(still(), 0, 0, scan);
  const double mid_s = 1e-6 * static_cast<double>(scan.timestamp_us());
  const auto near_face = [](double t_s) { return 20.0 + 20.0 * t_s - 2.25; };
  for (const std::size_t centre : {std::size_t{100}, std::size_t{300}}) {
    peak p;
    for (std::size_t a = centre - 5; a <= centre + 5; ++a)
      for (std::size_t j = 300; j < 500; ++j)
        if (scan.at(a, j) > p.value) p = {a, j, scan.at(a, j)};
    CAPTURE(centre);
    CHECK(p.value > 60);
    const double t_s = 1e-6 * static_cast<double>(scan.timestamps_us()[p.azimuth]);
    CHECK(std::abs(static_cast<double>(p.bin) - near_face(t_s) / 0.05) <= 2.0);
    CHECK(std::abs(static_cast<double>(p.bin) - near_face(mid_s) / 0.05) >= 20.0);
  }
  // Doppler uses the closing speed, the target's velocity included: the sensor stands still
  // and both cars recede at 20 m/s, so beta = 0.025 s puts them 0.5 m (10 bins) nearer.
  profile.doppler_beta_s = 0.025;
  polar_scan<std::uint8_t> shifted;
  sim::radar_simulator(world, profile, 5).simulate(still(), 0, 0, shifted);
  const peak a = brightest(scan, 300, 420);
  const peak b = brightest(shifted, 280, 420);
  CHECK(a.azimuth == doctest::Approx(static_cast<double>(b.azimuth)).epsilon(0.02));
  CHECK(static_cast<double>(a.bin) - static_cast<double>(b.bin) ==
        doctest::Approx(10.0).epsilon(0.15));
}
