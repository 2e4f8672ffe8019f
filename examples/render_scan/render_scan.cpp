// SPDX-License-Identifier: BSD-3-Clause
// render_scan: a Navtech polar PNG (Oxford / Boreas layout) to a Cartesian PNG image.
#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <radar_extract/io/cartesian_render.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/io/output_paths.hpp>
#include <radar_extract/io/png_image.hpp>
#include <radar_extract/io/staged_file.hpp>

#include "program.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "Render a Navtech polar radar PNG as a Cartesian image (forward up, sensor at the centre)"};
  std::string input;
  std::string output;
  std::optional<double> resolution;
  std::optional<double> offset;
  double extent = 75.0;
  double mpp = 0.25;
  double gamma = 1.0;
  bool nearest = false;
  bool raw_contrast = false;
  bool check = false;
  app.add_option("input", input, "Navtech polar PNG (Oxford, Boreas or Boreas-RT layout)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out,-o", output, "output PNG")->required();
  program::add_real(app, "--resolution", resolution, program::range_resolution,
                    "range resolution in m per bin (default: from the layout)");
  program::add_real(app, "--offset", offset, program::range_offset,
                    "range offset in m (default: from the layout)");
  program::add_real(app, "--extent", extent, radar_extract::positive,
                    "half-width of the image in metres (default 75)");
  program::add_real(app, "--mpp", mpp, radar_extract::positive, "metres per pixel (default 0.25)");
  program::add_real(app, "--gamma", gamma, radar_extract::positive,
                    "gamma applied after the contrast stretch (default 1)");
  app.add_flag("--nearest", nearest, "nearest-neighbour lookup instead of bilinear");
  app.add_flag("--raw", raw_contrast, "map bytes 0..255 directly instead of the auto contrast");
  app.add_flag("--check", check, "re-read the written image and fail unless it is non-blank");
  return program::run("render_scan", app, argc, argv, 1, [&] {
    radar_extract::io::check_output_paths({{"INPUT", input}}, {{"--out", output}});
    radar_extract::io::staged_file staged(output);
    radar_extract::io::navtech_png_options read_options;
    read_options.range_resolution = resolution;
    read_options.range_offset = offset;
    const auto scan = radar_extract::io::read_navtech_png(input, read_options);

    radar_extract::io::cartesian_render_options options;
    options.extent_m = extent;
    options.metres_per_pixel = mpp;
    options.interpolation = nearest ? radar_extract::io::polar_interpolation::nearest
                                    : radar_extract::io::polar_interpolation::bilinear;
    options.contrast = raw_contrast
                           ? radar_extract::io::render_contrast{0.0, 255.0, gamma}
                           : radar_extract::io::auto_contrast(scan.view(), 0.5, 0.999, gamma);
    const auto img = radar_extract::io::render_cartesian(scan.view(), options);
    radar_extract::io::write_png(staged.path(), img);
    staged.commit();
    fmt::print("{}: {} azimuths x {} bins, {:.5f} m/bin -> {} ({}x{} px, {} m/px)\n", input,
               scan.azimuth_count(), scan.bin_count(), scan.range_resolution(), output, img.width,
               img.height, mpp);
    if (check) {
      const auto back = radar_extract::io::read_png(output);
      std::size_t lit = 0;
      for (const auto v : back.pixels) lit += v > 0 ? 1U : 0U;
      if (back != img || lit < back.pixels.size() / 100) {
        fmt::print(stderr, "check failed: image differs or is almost blank ({} lit bytes)\n", lit);
        return 1;
      }
    }
    return 0;
  });
}
