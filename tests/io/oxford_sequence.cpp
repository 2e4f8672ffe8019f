// SPDX-License-Identifier: BSD-3-Clause
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/io/oxford_sequence.hpp>
#include <radar_extract/se2.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
using radar_extract::input_error;

TEST_CASE("oxford_sequence: radar.timestamps parsing") {
  std::istringstream good("1547131046353776 1\n1547131046606586 0\n");
  const auto t = io::read_oxford_timestamps(good, "radar.timestamps");
  REQUIRE(t.size() == 2);
  CHECK(t[1].timestamp_us == 1547131046606586);
  CHECK(t[1].valid == 0);
  std::istringstream back("20 1\n10 1\n");
  CHECK_THROWS_WITH_AS((void)io::read_oxford_timestamps(back, "r.ts"),
                       doctest::Contains("r.ts:2: timestamps do not increase"), input_error);
  std::istringstream bad("20 x\n");
  CHECK_THROWS_WITH_AS((void)io::read_oxford_timestamps(bad, "r.ts"),
                       doctest::Contains("r.ts:1: field 'valid'"), input_error);
}

TEST_CASE("oxford_sequence: a folder without radar.timestamps or ground truth") {
  const auto dir = radar_extract::test::output_dir() / "oxford_synthetic";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "radar");
  for (const std::int64_t t : {3000, 1000, 2000}) {
    radar_extract::polar_scan<std::uint8_t> scan(4, io::oxford_bin_count, 0.0432);
    for (std::size_t a = 0; a < 4; ++a) scan.timestamps_us()[a] = t + static_cast<std::int64_t>(a);
    io::write_navtech_png(dir / "radar" / (std::to_string(t) + ".png"), scan);
  }
  io::oxford_sequence seq(dir);
  REQUIRE(seq.size() == 3);
  CHECK(seq.timestamps() == std::vector<std::int64_t>{1000, 2000, 3000});
  CHECK(seq.ground_truth().empty());
  radar_extract::polar_scan<std::uint8_t> scan;
  REQUIRE(seq.next(scan));
  CHECK(scan.timestamp_us() == 1000);
  io::oxford_sequence_options opt;
  opt.require_ground_truth = true;
  CHECK_THROWS_WITH_AS((io::oxford_sequence{dir, opt}), doctest::Contains("radar_odometry.csv"),
                       input_error);
  CHECK_THROWS_AS(io::oxford_sequence{dir / "nothing"}, input_error);
}

TEST_CASE("oxford_sequence: the real tiny sequence, frame by frame, with chained ground truth") {
  const auto dir = radar_extract::test::data_dir("oxford_tiny");
  if (!dir) return;
  io::oxford_sequence seq(*dir);
  REQUIRE(seq.size() == 11);
  REQUIRE(seq.ground_truth().size() == 11);
  REQUIRE(seq.relative_ground_truth().size() == 10);
  CHECK(seq.ground_truth()[0].pose.isApprox(Eigen::Isometry3d::Identity()));
  const auto first = radar_extract::se2::from_se3(seq.relative_ground_truth()[0]);
  CHECK(first.x == doctest::Approx(2.40255));
  CHECK(first.y == doctest::Approx(-0.022744));
  CHECK(first.theta == doctest::Approx(-0.011546));
  radar_extract::polar_scan<std::uint8_t> scan;
  std::size_t k = 0;
  std::int64_t last = 0;
  while (seq.next(scan)) {
    CAPTURE(k);
    CHECK(scan.timestamp_us() == seq.timestamps()[k]);
    CHECK(scan.azimuth_count() == 400);
    CHECK(scan.bin_count() == 3768);
    CHECK(scan.timestamps_us()[0] > last);
    last = scan.timestamps_us()[399];
    CHECK(seq.ground_truth()[k].timestamp_us == scan.timestamp_us());
    ++k;
  }
  CHECK(k == 11);
  std::size_t n = 0;
  for (const auto& frame : seq.frames()) {
    CHECK(frame.timestamp_us() == seq.timestamps()[n]);
    ++n;
  }
  CHECK(n == 11);
  // Chained poses: the vehicle drives about 10 m/s forward along +x of the first scan.
  const auto end = seq.ground_truth().back().planar();
  CHECK(end.x > 15.0);
  CHECK(end.x < 40.0);
}
