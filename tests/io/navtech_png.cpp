// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <png.h>

#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/io/png_image.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
using radar_extract::input_error;
using radar_extract::polar_scan;

namespace {

polar_scan<std::uint8_t> synthetic_scan(std::size_t azimuths, std::size_t bins, double res,
                                        double offset, std::int64_t t0) {
  polar_scan<std::uint8_t> scan(azimuths, bins, res, offset);
  for (std::size_t a = 0; a < azimuths; ++a) {
    scan.timestamps_us()[a] = t0 + static_cast<std::int64_t>(a) * 625;
    scan.flags()[a] = static_cast<std::uint8_t>(a % 2 == 0 ? 255 : 3);
    for (std::size_t b = 0; b < bins; ++b)
      scan.at(a, b) = static_cast<std::uint8_t>((a * 31U + b * 7U) & 0xffU);
  }
  scan.set_timestamp_us(t0);
  return scan;
}

// The reference decoding of one row, byte by byte, to check the reader against.
std::int64_t reference_timestamp(const io::image& img, std::size_t row) {
  std::int64_t t = 0;
  for (std::size_t k = 0; k < 8; ++k)
    t |= static_cast<std::int64_t>(static_cast<std::uint64_t>(img.pixel(k, row)[0]) << (8 * k));
  return t;
}

std::filesystem::path out(const std::string& name) {
  return radar_extract::test::output_dir() / name;
}

// A 16-bit greyscale PNG written with libpng's simplified API.
void write_16bit_png(const std::filesystem::path& path, std::uint32_t w, std::uint32_t h) {
  ::png_image desc{};
  desc.version = PNG_IMAGE_VERSION;
  desc.width = w;
  desc.height = h;
  desc.format = PNG_FORMAT_LINEAR_Y;
  std::vector<std::uint16_t> px(std::size_t{w} * h, 1234);
  REQUIRE(png_image_write_to_file(&desc, path.string().c_str(), 0, px.data(), 0, nullptr) != 0);
}

// An 8-bit grey+alpha PNG written with libpng's simplified API.
void write_grey_alpha_png(const std::filesystem::path& path, std::uint32_t w, std::uint32_t h) {
  ::png_image desc{};
  desc.version = PNG_IMAGE_VERSION;
  desc.width = w;
  desc.height = h;
  desc.format = PNG_FORMAT_GA;
  std::vector<std::uint8_t> px(std::size_t{w} * h * 2, 77);
  REQUIRE(png_image_write_to_file(&desc, path.string().c_str(), 0, px.data(), 0, nullptr) != 0);
}

}  // namespace

TEST_CASE("navtech_png: write then read gives the identical scan for each known layout") {
  struct layout {
    std::size_t bins;
    double res;
    double offset;
    std::int64_t t0;
  };
  const layout layouts[] = {
      {io::oxford_bin_count, 0.0432, 0.0, 1547131046353776},
      {io::boreas_bin_count, 0.0596, -0.31, 1628166000000000},   // before the upgrade
      {io::boreas_bin_count, 0.04381, -0.31, 1632182400000000},  // at the upgrade
      {io::boreas_rt_bin_count, 0.04381, -0.31, 1700000000000000},
  };
  for (const auto& l : layouts) {
    CAPTURE(l.bins);
    const auto scan = synthetic_scan(8, l.bins, l.res, l.offset, l.t0);
    const auto path = out(std::to_string(l.t0) + ".png");
    io::write_navtech_png(path, scan);
    const auto back = io::read_navtech_png(path);
    CHECK(back.range_resolution() == l.res);
    CHECK(back.range_offset() == l.offset);
    CHECK(back == scan);
  }
}

TEST_CASE("navtech_png: the file-name timestamp wins, else row 0's") {
  auto scan = synthetic_scan(5, 20, 0.1, 0.0, 1000);
  scan.set_timestamp_us(123456);
  const auto named = out("123456.png");
  io::write_navtech_png(named, scan);
  io::navtech_png_options opt;
  opt.range_resolution = 0.1;
  CHECK(io::read_navtech_png(named, opt).timestamp_us() == 123456);
  const auto unnamed = out("scan_without_number.png");
  io::write_navtech_png(unnamed, scan);
  CHECK(io::read_navtech_png(unnamed, opt).timestamp_us() == 1000);
}

TEST_CASE("navtech_png: overrides and encoder size") {
  auto scan = synthetic_scan(4, io::oxford_bin_count, 0.0432, 0.0, 10);
  const auto bytes = io::write_navtech_png_memory(scan);
  io::navtech_png_options opt;
  opt.range_resolution = 0.05;
  opt.range_offset = 0.25;
  const auto back = io::read_navtech_png_memory(bytes, "x.png", opt);
  CHECK(back.range_resolution() == 0.05);
  CHECK(back.range_offset() == 0.25);
  opt.encoder_size = 8192;
  const auto small = io::read_navtech_png_memory(bytes, "x.png", opt);
  CHECK(small.encoder_size() == 8192);
  CHECK(small.azimuths_rad()[1] == doctest::Approx(1400.0 * 2.0 * std::numbers::pi / 8192.0));
  opt.encoder_size = 0;
  CHECK_THROWS_WITH_AS((void)io::read_navtech_png_memory(bytes, "x.png", opt),
                       doctest::Contains("encoder_size"), input_error);
}

TEST_CASE("navtech_png: unknown widths need an explicit resolution") {
  const auto scan = synthetic_scan(3, 100, 0.2, 0.0, 5);
  const auto bytes = io::write_navtech_png_memory(scan);
  CHECK_THROWS_WITH_AS((void)io::read_navtech_png_memory(bytes, "odd.png"),
                       doctest::Contains("range_resolution"), input_error);
  io::navtech_png_options opt;
  opt.range_resolution = 0.2;
  CHECK(io::read_navtech_png_memory(bytes, "odd.png", opt) == scan);
}

TEST_CASE("navtech_png: every bad input throws input_error naming the file and the reason") {
  SUBCASE("missing file") {
    CHECK_THROWS_WITH_AS((void)io::read_navtech_png(out("no_such_scan.png")),
                         doctest::Contains("no_such_scan.png: file not found"), input_error);
  }
  SUBCASE("not a PNG") {
    const auto path = out("not_a_png.png");
    {
      std::ofstream f(path);
      f << "GIF89a definitely not a png";
    }
    CHECK_THROWS_WITH_AS((void)io::read_navtech_png(path), doctest::Contains("not a PNG"),
                         input_error);
  }
  SUBCASE("truncated data") {
    const auto scan = synthetic_scan(50, io::oxford_bin_count, 0.0432, 0.0, 5);
    auto bytes = io::write_navtech_png_memory(scan);
    for (const std::size_t keep :
         {std::size_t{9}, std::size_t{40}, bytes.size() / 2, bytes.size() - 13}) {
      CAPTURE(keep);
      const std::span<const std::byte> cut(bytes.data(), keep);
      CHECK_THROWS_WITH_AS((void)io::read_navtech_png_memory(cut, "cut.png"),
                           doctest::Contains("cut.png"), input_error);
    }
  }
  SUBCASE("colour image") {
    const auto path = out("colour.png");
    io::write_png(path, io::image(40, 4, io::pixel_format::rgb8));
    CHECK_THROWS_WITH_AS((void)io::read_navtech_png(path), doctest::Contains("colour"),
                         input_error);
  }
  SUBCASE("16-bit image") {
    const auto path = out("sixteen.png");
    write_16bit_png(path, 40, 4);
    CHECK_THROWS_WITH_AS((void)io::read_navtech_png(path), doctest::Contains("16-bit"),
                         input_error);
  }
  SUBCASE("grey with alpha") {
    const auto path = out("grey_alpha.png");
    write_grey_alpha_png(path, 40, 4);
    CHECK_THROWS_WITH_AS((void)io::read_navtech_png(path), doctest::Contains("grey+alpha"),
                         input_error);
  }
  SUBCASE("11 columns or fewer") {
    for (const std::size_t w : {std::size_t{1}, std::size_t{11}}) {
      const auto path = out("narrow.png");
      io::write_png(path, io::image(w, 4, io::pixel_format::grey8));
      CHECK_THROWS_WITH_AS((void)io::read_navtech_png(path), doctest::Contains("columns"),
                           input_error);
    }
  }
  SUBCASE("encoder beyond the encoder size") {
    auto scan = synthetic_scan(4, 20, 0.1, 0.0, 5);
    scan.set_encoder(2, 5600);
    const auto path = out("bad_encoder.png");
    io::write_navtech_png(path, scan);
    io::navtech_png_options opt;
    opt.range_resolution = 0.1;
    CHECK_THROWS_WITH_AS((void)io::read_navtech_png(path, opt),
                         doctest::Contains("encoder value 5600"), input_error);
  }
  SUBCASE("timestamps going backwards") {
    auto scan = synthetic_scan(4, 20, 0.1, 0.0, 5000);
    scan.timestamps_us()[3] = 4000;
    const auto path = out("backwards.png");
    io::write_navtech_png(path, scan);
    io::navtech_png_options opt;
    opt.range_resolution = 0.1;
    CHECK_THROWS_WITH_AS((void)io::read_navtech_png(path, opt),
                         doctest::Contains("backwards.png: timestamps go backwards at azimuth 3"),
                         input_error);
  }
}

TEST_CASE("navtech_png: real Oxford scans load as documented") {
  const auto files = radar_extract::test::oxford_scan_files();
  if (files.empty()) return;
  REQUIRE(files.size() == 11);
  std::int64_t previous_last = 0;
  for (const auto& f : files) {
    CAPTURE(f);
    const auto scan = io::read_navtech_png(f);
    CHECK(scan.azimuth_count() == 400);
    CHECK(scan.bin_count() == 3768);
    CHECK(scan.range_resolution() == 0.0432);
    CHECK(scan.timestamp_us() == std::stoll(f.stem().string()));
    CHECK(scan.timestamps_us()[0] == scan.timestamp_us());
    CHECK(scan.timestamps_us()[0] > previous_last);
    previous_last = scan.timestamps_us()[399];
    // Against a plain byte-wise decode of the same file.
    const auto raw = io::read_png(f);
    REQUIRE(raw.width == 3779);
    bool rows_match = true;
    for (std::size_t a = 0; a < 400; ++a) {
      const auto enc = static_cast<std::uint16_t>(raw.pixel(8, a)[0] | (raw.pixel(9, a)[0] << 8));
      rows_match = rows_match && scan.timestamps_us()[a] == reference_timestamp(raw, a) &&
                   scan.encoders()[a] == enc && scan.flags()[a] == raw.pixel(10, a)[0] &&
                   std::equal(scan.row(a).begin(), scan.row(a).end(), raw.row(a).begin() + 11);
      if (a > 0) {
        CHECK(scan.timestamps_us()[a] > scan.timestamps_us()[a - 1]);
        CHECK((scan.encoders()[a] + 5600 - scan.encoders()[a - 1]) % 5600 == 14);
      }
    }
    CHECK(rows_match);
    CHECK(scan.azimuths_rad()[1] - scan.azimuths_rad()[0] ==
          doctest::Approx(14.0 * 2.0 * std::numbers::pi / 5600.0));
  }
}
