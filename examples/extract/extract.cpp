// SPDX-License-Identifier: BSD-3-Clause
// extract: runs any of the 13 extractors (by name, with a preset and parameters) on a Navtech
// polar PNG or a folder of them, writing the points as CSV and optionally a Cartesian overlay.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/io/cartesian_render.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/io/output_paths.hpp>
#include <radar_extract/io/png_image.hpp>
#include <radar_extract/io/staged_file.hpp>

#include "program.hpp"

namespace fs = std::filesystem;
namespace rx = radar_extract;
namespace ex = rx::extractors;

namespace {

std::vector<fs::path> inputs_of(const fs::path& input) {
  if (!fs::is_directory(input)) {
    if (!fs::exists(input)) throw rx::input_error(input.string(), "no such file or folder");
    return {input};
  }
  // A sequence folder holds its scans directly or in radar/ (Oxford, Boreas layout).
  const fs::path dir = fs::is_directory(input / "radar") ? input / "radar" : input;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".png") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw rx::input_error(dir.string(), "folder holds no .png scans");
  return files;
}

void list_extractors() {
  const auto& reg = ex::registry::builtin();
  for (const auto& name : reg.names()) {
    const auto& e = reg.entry(name);
    fmt::print("{}: {}\n", name, e.description);
    for (const char* preset : {"paper-F1", "paper-F2"}) {
      std::string values;
      for (const auto& [k, v] : reg.resolve(name, preset)) values += fmt::format(" {}={}", k, v);
      fmt::print("  {}:{}\n", preset, values);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Extract radar point clouds with any of the 13 extractors of \"The Finer Points\""};
  std::string name;
  std::string preset;
  std::vector<std::string> params;
  std::optional<double> resolution;
  std::optional<double> offset;
  std::optional<double> min_range;
  std::optional<double> max_range;
  std::string image;
  std::string out;
  std::string input;
  bool list = false;
  app.add_option("--extractor", name,
                 "ca, cago, caso, is, vi, os, tm, msca, bfar, kstrong, cen2018, cen2019, cfear");
  app.add_option("--preset", preset, "paper-F1, paper-F2 (Table I, as coded) or defaults");
  app.add_option("--param", params, "KEY=VALUE, applied after the preset (repeatable)");
  program::add_real(app, "--resolution", resolution, program::range_resolution,
                    "range resolution in m per bin (default: layout)");
  program::add_real(app, "--range-offset", offset, program::range_offset,
                    "range offset in m (default: layout)");
  program::add_real(app, "--min-range", min_range, program::range_metres,
                    "closest range tested in m");
  program::add_real(app, "--max-range", max_range, program::range_metres,
                    "farthest range tested in m");
  app.add_option("--image", image, "also write a Cartesian overlay PNG (first scan)");
  app.add_option("--out", out, "points CSV");
  app.add_option("input", input, "polar PNG or sequence folder");
  app.add_flag("--list", list, "list the extractors, their parameters and presets, then exit");
  return program::run("extract", app, argc, argv, 1, [&] {
    if (list) {
      list_extractors();
      return 0;
    }
    if (name.empty())
      throw rx::input_error("--extractor", "required; valid names: " +
                                               ex::join_names(ex::registry::builtin().names()));
    if (out.empty()) throw rx::input_error("--out", "required (points CSV)");
    if (input.empty()) throw rx::input_error("INPUT", "required (polar PNG or sequence folder)");
    if (!preset.empty() && preset != "paper-F1" && preset != "paper-F2" && preset != "defaults")
      throw rx::input_error("--preset " + preset, "unknown; valid presets: paper-F1, paper-F2");
    auto values = ex::parse_key_values(params);
    if (min_range) values.emplace_back("min_range", fmt::format("{}", *min_range));
    if (max_range) values.emplace_back("max_range", fmt::format("{}", *max_range));
    const auto extractor = ex::make_extractor(name, preset, values);

    rx::io::navtech_png_options options;
    options.range_resolution = resolution;
    options.range_offset = offset;
    const auto files = inputs_of(input);
    // Outputs never overwrite the input or each other, and replace their targets only once
    // every scan has been processed (a corrupt scan leaves the old files as they were).
    rx::io::check_output_paths({{"INPUT", input}}, {{"--out", out}, {"--image", image}});
    program::text_output csv(out);
    std::optional<rx::io::staged_file> image_file;
    if (!image.empty()) image_file.emplace(image);
    fmt::print(csv.get(), "azimuth_index,timestamp_us,range_m,azimuth_rad,x_m,y_m,intensity\n");
    std::size_t total = 0;
    for (std::size_t f = 0; f < files.size(); ++f) {
      const auto scan = rx::io::read_navtech_png(files[f], options);
      rx::validate(scan.view(), files[f].string());
      auto cloud = rx::extract(extractor, scan.view());
      std::stable_sort(cloud.points.begin(), cloud.points.end(),
                       [](const rx::radar_point& a, const rx::radar_point& b) {
                         return a.azimuth_index != b.azimuth_index
                                    ? a.azimuth_index < b.azimuth_index
                                    : a.range_m < b.range_m;
                       });
      for (const auto& p : cloud) {
        fmt::print(csv.get(), "{},{},{:.6f},{:.9f},{:.6f},{:.6f},{:.3f}\n", p.azimuth_index,
                   p.timestamp_us, p.range_m, p.azimuth_rad, p.x_m, p.y_m, p.intensity);
      }
      total += cloud.size();
      if (f == 0 && image_file) {
        rx::io::cartesian_render_options render;
        render.extent_m = std::min(200.0, max_range.value_or(80.0) * 1.05);
        render.metres_per_pixel = render.extent_m / 500.0;
        render.contrast = rx::io::auto_contrast(scan.view(), 0.5, 0.999);
        auto img = rx::io::render_cartesian(scan.view(), render);
        rx::io::draw_point_cloud(img, cloud, render, {});
        rx::io::write_png(image_file->path(), img);
      }
    }
    csv.commit();
    if (image_file) image_file->commit();
    fmt::print("{}: {} scan(s), {} points ({:.1f} per scan) -> {}\n", name, files.size(), total,
               static_cast<double>(total) / static_cast<double>(files.size()), out);
    return 0;
  });
}
