// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include <doctest/doctest.h>

#include <radar_extract/io/cartesian_render.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/io/png_image.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
using radar_extract::input_error;
using radar_extract::polar_scan;

namespace {

// A scan whose rows start half-way round (as real sweeps do) with a pattern in every bin.
polar_scan<std::uint8_t> rotated_scan(std::size_t azimuths, std::size_t bins, double res) {
  polar_scan<std::uint8_t> scan(azimuths, bins, res, 0.0);
  for (std::size_t a = 0; a < azimuths; ++a) {
    scan.set_encoder(a,
                     static_cast<std::uint16_t>(((a + azimuths / 3) % azimuths) * 5600 / azimuths));
    for (std::size_t b = 0; b < bins; ++b)
      scan.at(a, b) = static_cast<std::uint8_t>((a * 53U + b * 11U) % 251U);
  }
  return scan;
}

// Plain nearest lookup: the row with the smallest wrapped angle difference, nearest bin.
std::uint8_t reference_nearest(const polar_scan<std::uint8_t>& scan, double x, double y) {
  const double r = std::hypot(x, y);
  const double bin = (r - scan.range_offset()) / scan.range_resolution();
  if (bin < -0.5 || bin > static_cast<double>(scan.bin_count()) - 0.5) return 0;
  const double phi = std::atan2(y, x);
  std::size_t best = 0;
  double best_d = 1e9;
  for (std::size_t a = 0; a < scan.azimuth_count(); ++a) {
    const double d = std::abs(std::remainder(phi - scan.azimuths_rad()[a], 2.0 * std::numbers::pi));
    if (d < best_d) {
      best_d = d;
      best = a;
    }
  }
  const auto b = static_cast<std::size_t>(
      std::clamp(std::round(bin), 0.0, static_cast<double>(scan.bin_count() - 1)));
  return scan.at(best, b);
}

}  // namespace

TEST_CASE("cartesian_render: nearest lookup equals a brute-force reference") {
  const auto scan = rotated_scan(60, 40, 0.5);
  io::cartesian_render_options o;
  o.metres_per_pixel = 0.5;
  o.extent_m = 22.0;
  o.interpolation = io::polar_interpolation::nearest;
  const auto img = io::render_cartesian(scan.view(), o);
  REQUIRE(img.width == 88);
  std::size_t mismatches = 0;
  for (std::size_t r = 0; r < img.height; ++r) {
    for (std::size_t c = 0; c < img.width; ++c) {
      const double x = (44.0 - (static_cast<double>(r) + 0.5)) * 0.5;
      const double y = ((static_cast<double>(c) + 0.5) - 44.0) * 0.5;
      const std::uint8_t* p = img.pixel(c, r);
      CHECK(p[0] == p[1]);
      if (p[0] != reference_nearest(scan, x, y)) ++mismatches;
    }
  }
  CHECK(mismatches == 0);
}

TEST_CASE("cartesian_render: bilinear of a constant scan is constant inside the range") {
  polar_scan<float> scan(100, 50, 1.0, 0.0);
  for (auto& s : scan.samples()) s = 100.0F;
  io::cartesian_render_options o;
  o.metres_per_pixel = 1.0;
  o.extent_m = 60.0;
  io::render_contrast c;
  c.black_level = 0.0;
  c.white_level = 200.0;
  o.contrast = c;
  const auto img = io::render_cartesian(scan.view(), o);
  // Pixel (60, 50) is 10 m ahead: inside; the corner is ~84 m away: outside.
  CHECK(img.pixel(60, 50)[0] == 128);
  CHECK(img.pixel(0, 0)[0] == 0);
}

TEST_CASE("cartesian_render: a return ahead appears above the centre, one to +y on the right") {
  polar_scan<std::uint8_t> scan(400, 200, 0.1, 0.0);
  // A small patch of returns (a few rows and bins) around each target, so the pixel centre
  // that the target maps to falls on it whatever the rounding.
  for (int d = -2; d <= 2; ++d) {
    for (std::size_t b = 0; b < 11; ++b) {
      scan.at(static_cast<std::size_t>((400 + d) % 400), 145 + b) = 255;  // +x at 15 m
      scan.at(static_cast<std::size_t>(100 + d), 95 + b) = 255;           // +y at 10 m
    }
  }
  io::cartesian_render_options o;
  o.metres_per_pixel = 0.5;
  o.extent_m = 20.0;
  o.interpolation = io::polar_interpolation::nearest;
  const auto img = io::render_cartesian(scan.view(), o);
  const auto p_ahead = io::metres_to_pixel(o, 15.0, 0.0);
  const auto p_right = io::metres_to_pixel(o, 0.0, 10.0);
  CHECK(p_ahead[1] < 40.0 / 2.0);
  CHECK(p_right[0] > 40.0 / 2.0);
  CHECK(img.pixel(static_cast<std::size_t>(std::lround(p_ahead[0])),
                  static_cast<std::size_t>(std::lround(p_ahead[1])))[0] == 255);
  CHECK(img.pixel(static_cast<std::size_t>(std::lround(p_right[0])),
                  static_cast<std::size_t>(std::lround(p_right[1])))[0] == 255);
  CHECK(img.pixel(40, 70)[0] == 0);  // behind: dark
  CHECK(img.pixel(20, 40)[0] == 0);  // left: dark
}

TEST_CASE("cartesian_render: point clouds are drawn in their colours") {
  io::cartesian_render_options o;
  o.metres_per_pixel = 1.0;
  o.extent_m = 10.0;
  io::image img(20, 20, io::pixel_format::rgb8);
  radar_extract::point_cloud a;
  a.push_back(radar_extract::make_point(5.0, 0.0, 0, 0, 1.0F));
  radar_extract::point_cloud b;
  b.push_back(radar_extract::make_point(5.0, std::numbers::pi / 2, 0, 0, 1.0F));
  b.push_back(radar_extract::make_point(500.0, 0.0, 0, 0, 1.0F));  // outside: skipped
  io::point_style sa;
  sa.colour = io::palette_colour(0);
  sa.shape = io::marker_shape::cross;
  io::point_style sb;
  sb.colour = io::palette_colour(1);
  sb.radius_px = 0;
  io::draw_point_cloud(img, a, o, sa);
  io::draw_point_cloud(img, b, o, sb);
  // (x=5, y=0) -> column 9.5 rounds to 10, row 4.5 rounds to 5 (lround rounds half away).
  const auto pa = io::metres_to_pixel(o, 5.0, 0.0);
  const auto ca = static_cast<std::size_t>(std::lround(pa[0]));
  const auto ra = static_cast<std::size_t>(std::lround(pa[1]));
  CHECK(img.pixel(ca, ra)[0] == sa.colour.r);
  CHECK(img.pixel(ca + 1, ra)[1] == sa.colour.g);
  CHECK(img.pixel(ca + 1, ra + 1)[0] == 0);  // cross, not square
  const auto pb = io::metres_to_pixel(o, b[0].x_m, b[0].y_m);
  CHECK(img.pixel(static_cast<std::size_t>(std::lround(pb[0])),
                  static_cast<std::size_t>(std::lround(pb[1])))[1] == sb.colour.g);
  CHECK(io::palette_colour(0).r != io::palette_colour(1).r);
}

TEST_CASE("cartesian_render: bad options throw input_error") {
  const auto scan = rotated_scan(10, 10, 1.0);
  io::cartesian_render_options o;
  o.metres_per_pixel = 0.0;
  CHECK_THROWS_AS((void)io::render_cartesian(scan.view(), o), input_error);
  o.metres_per_pixel = 1e-6;
  CHECK_THROWS_WITH_AS((void)io::render_cartesian(scan.view(), o), doctest::Contains("16384"),
                       input_error);
  o = {};
  o.contrast.white_level = o.contrast.black_level;
  CHECK_THROWS_AS((void)io::render_cartesian(scan.view(), o), input_error);
  io::image grey(4, 4, io::pixel_format::grey8);
  CHECK_THROWS_AS((void)io::draw_point_cloud(grey, {}, io::cartesian_render_options{}),
                  input_error);
}

TEST_CASE("cartesian_render: a real Oxford scan renders and is written") {
  const auto dir = radar_extract::test::data_dir("oxford_tiny");
  if (!dir) return;
  const auto scan = io::read_navtech_png(*dir / "radar" / "1547131046353776.png");
  io::cartesian_render_options o;
  o.metres_per_pixel = 0.25;
  o.extent_m = 50.0;
  o.contrast = io::auto_contrast(scan.view());
  CHECK(o.contrast.white_level > o.contrast.black_level);
  const auto img = io::render_cartesian(scan.view(), o);
  std::size_t bright = 0;
  for (std::size_t i = 0; i < img.pixels.size(); i += 3) bright += img.pixels[i] > 128 ? 1U : 0U;
  CHECK(bright > 500);  // buildings and walls
  const auto path = radar_extract::test::output_dir() / "oxford_1547131046353776_cartesian.png";
  io::write_png(path, img);
  CHECK(io::read_png(path) == img);
}
