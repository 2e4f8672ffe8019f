// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/io/png_image.hpp>
#include <radar_extract/io/radiate.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
using radar_extract::input_error;

namespace {

// A synthetic RADIATE folder: Navtech_Polar/000001..3.png (576 rows x 400 columns, drawn
// directly as an image so the test does not depend on the writer) and Navtech_Polar.txt.
std::filesystem::path make_radiate_folder() {
  const auto dir = radar_extract::test::output_dir() / "radiate_synthetic";
  std::filesystem::create_directories(dir / "Navtech_Polar");
  for (int f = 1; f <= 3; ++f) {
    io::image img(400, 576, io::pixel_format::grey8);
    for (std::size_t r = 0; r < 576; ++r)
      for (std::size_t c = 0; c < 400; ++c)
        img.pixel(c, r)[0] =
            static_cast<std::uint8_t>((c * 3U + r * 5U + static_cast<unsigned>(f)) & 0xffU);
    io::write_png(io::radiate_frame_path(dir, f), img);
  }
  std::ofstream txt(dir / "Navtech_Polar.txt");
  txt << "Frame: 000001 Time: 1574859771.744660272\n"
         "Frame: 000002 Time: 1574859771.994660999\n"
         "Frame: 000003 Time: 1574859772.244661\n";
  return dir;
}

}  // namespace

TEST_CASE("radiate: timestamps file parses exactly and round trips") {
  const auto dir = make_radiate_folder();
  const auto times = io::read_radiate_timestamps(dir / "Navtech_Polar.txt");
  REQUIRE(times.size() == 3);
  CHECK(times[0].frame == 1);
  CHECK(times[0].timestamp_us == 1574859771744660);
  CHECK(times[1].timestamp_us == 1574859771994660);  // truncated, not rounded
  CHECK(times[2].timestamp_us == 1574859772244661);
  std::stringstream s;
  io::write_radiate_timestamps(s, times);
  CHECK(s.str().rfind("Frame: 000001 Time: 1574859771.744660\n", 0) == 0);
  CHECK(io::read_radiate_timestamps(s, "rt.txt") == times);
}

TEST_CASE("radiate: the transposed PNG becomes an azimuth-major scan") {
  const auto dir = make_radiate_folder();
  const auto times = io::read_radiate_timestamps(dir / "Navtech_Polar.txt");
  const auto scan = io::read_radiate_png(io::radiate_frame_path(dir, 2), times[1].timestamp_us);
  REQUIRE(scan.azimuth_count() == 400);
  REQUIRE(scan.bin_count() == 576);
  CHECK(scan.range_resolution() == io::radiate_range_resolution);
  CHECK(scan.timestamp_us() == times[1].timestamp_us);
  bool all = true;
  for (std::size_t a = 0; a < 400; ++a)
    for (std::size_t b = 0; b < 576; ++b)
      all = all && scan.at(a, b) == static_cast<std::uint8_t>((a * 3U + b * 5U + 2U) & 0xffU);
  CHECK(all);
  CHECK(scan.azimuths_rad()[100] == doctest::Approx(std::numbers::pi / 2));
  CHECK(scan.encoders()[1] == 14);
  CHECK(scan.timestamps_us()[0] == times[1].timestamp_us);
  CHECK(scan.timestamps_us()[200] == times[1].timestamp_us + 125000);
  radar_extract::validate(scan.view(), "radiate");
}

TEST_CASE("radiate: write then read, options and errors") {
  radar_extract::polar_scan<std::uint8_t> scan(7, 5, 0.2);
  for (std::size_t i = 0; i < scan.samples().size(); ++i)
    scan.samples()[i] = static_cast<std::uint8_t>(i * 9U);
  const auto path = radar_extract::test::output_dir() / "radiate_rt.png";
  io::write_radiate_png(path, scan);
  io::radiate_options opt;
  opt.range_resolution = 0.2;
  opt.sweep_duration_us = 0;
  const auto back = io::read_radiate_png(path, 42, opt);
  CHECK(std::equal(back.samples().begin(), back.samples().end(), scan.samples().begin()));
  CHECK(back.timestamps_us()[6] == 42);
  CHECK(back.azimuths_rad()[1] == doctest::Approx(2.0 * std::numbers::pi / 7.0));
  CHECK_THROWS_WITH_AS((void)io::read_radiate_png(path.parent_path() / "nope.png", 0),
                       doctest::Contains("file not found"), input_error);
  io::image colour(4, 4, io::pixel_format::rgb8);
  colour.pixel(1, 2)[2] = 9;
  const auto cpath = radar_extract::test::output_dir() / "radiate_colour.png";
  io::write_png(cpath, colour);
  CHECK_THROWS_WITH_AS((void)io::read_radiate_png(cpath, 0), doctest::Contains("unequal channels"),
                       input_error);
  opt.range_resolution = -1.0;
  CHECK_THROWS_AS((void)io::read_radiate_png(path, 0, opt), input_error);
  std::istringstream bad("Frame: 000001 Time: 1574859771.74x\n");
  CHECK_THROWS_WITH_AS((void)io::read_radiate_timestamps(bad, "N.txt"),
                       doctest::Contains("N.txt:1: field 'Time'"), input_error);
  std::istringstream wrong("Frame 000001 Time 1.0\n");
  CHECK_THROWS_WITH_AS((void)io::read_radiate_timestamps(wrong, "N.txt"),
                       doctest::Contains("N.txt:1"), input_error);
}
