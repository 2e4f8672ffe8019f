// SPDX-License-Identifier: BSD-3-Clause
#include <cstdint>
#include <filesystem>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/io/boreas_sequence.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
using radar_extract::input_error;
using radar_extract::polar_scan;

namespace {

polar_scan<std::uint8_t> small_boreas_scan(std::int64_t t0, std::size_t bins,
                                           double resolution = 0.0596) {
  polar_scan<std::uint8_t> scan(16, bins, resolution, -0.31);
  for (std::size_t a = 0; a < 16; ++a) {
    scan.timestamps_us()[a] = t0 + static_cast<std::int64_t>(a) * 15625;
    for (std::size_t b = 0; b < bins; ++b)
      scan.at(a, b) = static_cast<std::uint8_t>((a + b + static_cast<std::size_t>(t0 % 7)) % 256);
  }
  scan.set_timestamp_us(t0);
  return scan;
}

std::filesystem::path fresh(const std::string& name) {
  const auto dir = radar_extract::test::output_dir() / name;
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace

TEST_CASE("boreas_sequence: the writer's output reads back lazily with ground truth") {
  // The folder date (before the upgrade) decides the resolution even though the frame
  // stamps are later.
  const auto dir = fresh("boreas-2021-08-05-13-34");
  std::vector<polar_scan<std::uint8_t>> written;
  {
    io::boreas_sequence_writer w(dir);
    for (int k = 0; k < 3; ++k) {
      const std::int64_t t = 1700000000000000 + k * 250000;
      written.push_back(small_boreas_scan(t, io::boreas_bin_count));
      Eigen::Isometry3d pose =
          io::boreas_pose_record::make_pose(10.0 * k, 1.0, 2.0, 3.1, 0.01, 0.2 * k);
      if (k == 1) {
        w.write_frame(written.back());  // a frame without a pose
      } else {
        w.write_frame(written.back(), pose);
      }
    }
    CHECK(w.frames() == 3);
  }
  io::boreas_sequence seq(dir);
  REQUIRE(seq.size() == 3);
  CHECK(seq.date_range_resolution() == io::boreas_old_range_resolution);
  CHECK(seq.timestamps()[1] == 1700000000250000);
  REQUIRE(seq.ground_truth().size() == 2);
  CHECK_FALSE(seq.ground_truth_at(1700000000250000).has_value());
  const auto gt2 = seq.ground_truth_at(1700000000500000);
  REQUIRE(gt2.has_value());
  CHECK(gt2->easting == doctest::Approx(20.0));
  CHECK(gt2->heading == doctest::Approx(0.4));
  CHECK(seq.ground_truth_trajectory().size() == 2);
  polar_scan<std::uint8_t> scan;
  std::size_t k = 0;
  while (seq.next(scan)) {
    CAPTURE(k);
    CHECK(scan == written[k]);
    ++k;
  }
  CHECK(k == 3);
  k = 0;
  for (const auto& frame : seq.frames()) CHECK(frame == written[k++]);
  CHECK(k == 3);
  seq.seek(2);
  CHECK(seq.next(scan));
  CHECK_FALSE(seq.next(scan));
  io::boreas_sequence_options opt;
  opt.range_resolution = 0.05;
  CHECK(io::boreas_sequence(dir, opt).read_frame(0).range_resolution() == 0.05);
}

TEST_CASE("boreas_sequence: without a dated folder name the first frame's time decides") {
  const auto dir = fresh("boreas_undated");
  {
    io::boreas_sequence_writer w(dir);
    w.write_frame(small_boreas_scan(io::boreas_resolution_upgrade_us + 5, io::boreas_bin_count,
                                    io::boreas_new_range_resolution));
  }
  io::boreas_sequence seq(dir);
  CHECK(seq.date_range_resolution() == io::boreas_new_range_resolution);
  CHECK(seq.read_frame(0).range_resolution() == io::boreas_new_range_resolution);
  CHECK(seq.ground_truth().empty());
}

TEST_CASE("boreas_sequence: the writer refuses a range its readers would not infer") {
  // An F1 (0.0596 m) scan dated after the firmware upgrade would read back at 0.04381 m.
  const auto dir = fresh("boreas_writer_mismatch");
  io::boreas_sequence_writer w(dir);
  const auto late = small_boreas_scan(io::boreas_resolution_upgrade_us + 5, io::boreas_bin_count);
  CHECK_THROWS_WITH_AS(w.write_frame(late),
                       doctest::Contains("a reader of this folder infers 0.04381"), input_error);
  CHECK(w.frames() == 0);
  // An unknown layout has no inferable range at all.
  CHECK_THROWS_WITH_AS(
      w.write_frame(small_boreas_scan(io::boreas_resolution_upgrade_us + 5, 100, 0.05)),
      doctest::Contains("100 range bins"), input_error);
  // The folder's date is its first frame's: a later F2 frame is refused in an F1 folder.
  const auto early_dir = fresh("boreas_writer_f1");
  io::boreas_sequence_writer f1(early_dir);
  f1.write_frame(
      small_boreas_scan(io::boreas_resolution_upgrade_us - 1000000, io::boreas_bin_count));
  CHECK_THROWS_AS(
      f1.write_frame(small_boreas_scan(io::boreas_resolution_upgrade_us + 5, io::boreas_bin_count,
                                       io::boreas_new_range_resolution)),
      input_error);
  // What it accepts reads back with the resolution it had.
  f1.write_frame(small_boreas_scan(io::boreas_resolution_upgrade_us + 5, io::boreas_bin_count));
  CHECK(io::boreas_sequence(early_dir).read_frame(1).range_resolution() ==
        io::boreas_old_range_resolution);
}

TEST_CASE("boreas_sequence: missing folders and ground truth are reported") {
  CHECK_THROWS_WITH_AS(io::boreas_sequence{fresh("boreas_missing")},
                       doctest::Contains("folder not found"), input_error);
  const auto dir = fresh("boreas_no_gt");
  std::filesystem::create_directories(dir / "radar");
  CHECK_THROWS_WITH_AS(io::boreas_sequence{dir}, doctest::Contains("no <timestamp>.png"),
                       input_error);
  io::write_navtech_png(dir / "radar" / "1000.png", small_boreas_scan(1000, 3360));
  io::boreas_sequence_options opt;
  opt.require_ground_truth = true;
  CHECK_THROWS_WITH_AS((io::boreas_sequence{dir, opt}), doctest::Contains("radar_poses.csv"),
                       input_error);
  CHECK(io::boreas_sequence(dir).size() == 1);
}
