// SPDX-License-Identifier: BSD-3-Clause
// extract: runs any of the 13 extractors (by name, with a preset and parameters) on a Navtech
// polar PNG or a folder of them, or every scan of a dataset spec (oxford:DIR, boreas:DIR,
// radiate:DIR, sim-NAME[/SEQ]: eval::open_dataset, as the other programs), writing the points
// as CSV and optionally a Cartesian overlay. The point count is the extractor's output; the
// odometry's ICP then drops points outside icp.min_range_m..max_range_m (odometry prints both).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <radar_extract/eval/dataset_source.hpp>
#include <radar_extract/eval/work_queue.hpp>
#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/io/cartesian_render.hpp>
#include <radar_extract/io/dataset_spec.hpp>
#include <radar_extract/io/interrupt_cleanup.hpp>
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

/// One scan on its way through extract: where it comes from, then its points and CSV rows.
struct scan_job {
  std::optional<fs::path> file;  ///< a PNG the worker reads, else `frame` was read in order
  rx::eval::source_frame frame;
  std::string where;   ///< the scan's name for messages
  std::string preset;  ///< the preset it was extracted with
  rx::point_cloud cloud;
  std::string rows;  ///< its CSV rows
};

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
  std::size_t threads = 0;
  app.add_option("--extractor", name,
                 "ca, cago, caso, is, vi, os, tm, msca, bfar, kstrong, cen2018, cen2019, cfear");
  app.add_option("--preset", preset,
                 "paper-F1, paper-F2 (Table I, as coded), defaults, or auto (from each scan's "
                 "layout, io::auto_preset)");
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
  app.add_option("input", input,
                 "polar PNG, sequence folder, or " + std::string(rx::io::dataset_spec_forms));
  program::add_count(app, "--threads", threads, program::thread_count,
                     "scans extracted in parallel (0 = every core; the output is the same)");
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
    if (!preset.empty() && preset != "paper-F1" && preset != "paper-F2" && preset != "defaults" &&
        preset != "auto")
      throw rx::input_error("--preset " + preset,
                            "unknown; valid presets: paper-F1, paper-F2, defaults, auto");
    auto values = ex::parse_key_values(params);
    if (min_range) values.emplace_back("min_range", fmt::format("{}", *min_range));
    if (max_range) values.emplace_back("max_range", fmt::format("{}", *max_range));
    // One extractor per preset in use (auto: the preset of each scan's layout).
    std::map<std::string, ex::any_extractor> extractors;
    const auto extractor_for = [&](const std::string& p) -> const ex::any_extractor& {
      auto it = extractors.find(p);
      if (it == extractors.end())
        it = extractors.emplace(p, ex::make_extractor(name, p, values)).first;
      return it->second;
    };
    (void)extractor_for(preset == "auto" ? "defaults" : preset);  // validate before reading

    // The scans: a dataset spec (a RADIATE folder counts as radiate:DIR), else PNG files.
    std::vector<rx::eval::frame_sequence> sequences;
    std::vector<fs::path> files;
    std::optional<rx::io::dataset_spec> spec;
    if (rx::io::looks_like_dataset_spec(input))
      spec = rx::io::parse_dataset_spec(input);
    else if (fs::is_directory(fs::path(input) / "Navtech_Polar"))
      spec = rx::io::parse_dataset_spec("radiate:" + input);
    if (spec) {
      rx::eval::dataset_options o;
      o.io.range_resolution = resolution;
      o.io.range_offset = offset;
      sequences = rx::eval::open_dataset(*spec, o);
    } else {
      files = inputs_of(input);
    }
    rx::io::navtech_png_options options;
    options.range_resolution = resolution;
    options.range_offset = offset;
    // Outputs never overwrite the input or each other, and replace their targets only once
    // every scan has been processed (a corrupt scan leaves the old files as they were).
    const fs::path input_path = spec ? spec->folder : fs::path(input);
    rx::io::check_output_paths({{"INPUT", input_path}}, {{"--out", out}, {"--image", image}});
    program::text_output csv(out);
    std::optional<rx::io::staged_file> image_file;
    if (!image.empty()) image_file.emplace(image);
    // Scans go in batches: read (PNG files) and extracted in parallel, written in input order,
    // so the output is the same for any --threads. A dataset sequence is read in order.
    std::size_t next_file = 0, next_sequence = 0;
    const auto next_job = [&](scan_job& job) -> bool {
      if (next_file < files.size()) {
        job.file = files[next_file];
        job.where = files[next_file++].string();
        return true;
      }
      while (next_sequence < sequences.size()) {
        auto& q = sequences[next_sequence];
        if (q.next(job.frame)) {
          job.where = q.last_frame();
          return true;
        }
        ++next_sequence;
      }
      return false;
    };
    std::mutex extractors_mutex;
    const auto process = [&](scan_job& job) {
      if (job.file) job.frame.scan = rx::io::read_navtech_png(*job.file, options);
      const auto& scan = job.frame.scan;
      rx::validate(scan.view(), job.where);
      job.preset = preset == "auto" ? rx::io::auto_preset(scan.bin_count(), scan.range_resolution())
                                    : preset;
      const ex::any_extractor* x = nullptr;
      {
        const std::lock_guard lock(extractors_mutex);
        x = &extractor_for(job.preset);
      }
      job.cloud = rx::extract(*x, scan.view());
      std::stable_sort(job.cloud.points.begin(), job.cloud.points.end(),
                       [](const rx::radar_point& a, const rx::radar_point& b) {
                         return a.azimuth_index != b.azimuth_index
                                    ? a.azimuth_index < b.azimuth_index
                                    : a.range_m < b.range_m;
                       });
      job.rows.clear();
      for (const auto& q : job.cloud)
        fmt::format_to(std::back_inserter(job.rows), "{},{},{:.6f},{:.9f},{:.6f},{:.6f},{:.3f}\n",
                       q.azimuth_index, q.timestamp_us, q.range_m, q.azimuth_rad, q.x_m, q.y_m,
                       q.intensity);
    };
    const std::size_t workers = rx::eval::resolve_thread_count(threads);
    std::vector<scan_job> batch(4 * workers);
    fmt::print(csv.get(), "azimuth_index,timestamp_us,range_m,azimuth_rad,x_m,y_m,intensity\n");
    std::size_t total = 0, scans = 0;
    std::map<std::string, std::size_t> presets_used;
    for (;;) {
      std::size_t filled = 0;
      for (; filled < batch.size(); ++filled) {
        batch[filled].file.reset();
        if (!next_job(batch[filled])) break;
      }
      if (filled == 0) break;
      rx::eval::run_parallel(filled, workers, [&](std::size_t i) { process(batch[i]); });
      for (std::size_t i = 0; i < filled; ++i) {
        const scan_job& job = batch[i];
        std::fputs(job.rows.c_str(), csv.get());
        ++presets_used[job.preset.empty() ? "defaults" : job.preset];
        total += job.cloud.size();
        if (scans++ == 0 && image_file) {
          rx::io::cartesian_render_options render;
          render.extent_m = std::min(200.0, max_range.value_or(80.0) * 1.05);
          render.metres_per_pixel = render.extent_m / 500.0;
          render.contrast = rx::io::auto_contrast(job.frame.scan.view(), 0.5, 0.999);
          auto img = rx::io::render_cartesian(job.frame.scan.view(), render);
          rx::io::draw_point_cloud(img, job.cloud, render, {});
          rx::io::write_png(image_file->path(), img);
        }
      }
    }
    if (scans == 0) throw rx::input_error(input, "no scans");
    {
      // Both outputs are published together: a SIGINT or SIGTERM between the two renames is
      // acted on after the second, so a signal leaves both old or both new.
      const rx::io::interrupt_cleanup::signals_deferred publishing;
      csv.commit();
      if (image_file) image_file->commit();
    }
    std::string used;
    for (const auto& [p, n] : presets_used) used += (used.empty() ? "" : ", ") + p;
    fmt::print("{} ({}): {} scan(s), {} points ({:.1f} per scan, extractor output) -> {}\n", name,
               used, scans, total, static_cast<double>(total) / static_cast<double>(scans), out);
    return 0;
  });
}
