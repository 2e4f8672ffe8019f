// SPDX-License-Identifier: BSD-3-Clause
// simulate: writes a simulated sequence in the Boreas layout
//   <out>/<sequence>/radar/<timestamp_us>.png and <out>/<sequence>/applanix/radar_poses.csv
// from a built-in dataset (--dataset sim-F2 --sequence 1) or a user scene (--scene file.json).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <radar_extract/io/boreas_poses.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/sim/dataset.hpp>
#include <radar_extract/sim/enu_frame.hpp>
#include <radar_extract/sim/sequence.hpp>

namespace re = radar_extract;
namespace sim = radar_extract::sim;

namespace {

Eigen::Vector2d vec2(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
    throw re::input_error(where, "expected [x, y]");
  return {j[0].get<double>(), j[1].get<double>()};
}

/// A user scene and drive from JSON:
/// {"walls": [{"a": [x,y], "b": [x,y], "reflectivity_db": 0, "roughness_m": 0.05, "occludes":
/// true}],
///  "boxes": [{"centre": [x,y], "heading_rad": 0, "length_m": 4.5, "width_m": 1.8,
///             "reflectivity_db": 3, "travel": [dx,dy], "speed_mps": 0}],
///  "poles": [{"centre": [x,y], "radius_m": 0.15, "reflectivity_db": 6}],
///  "clusters": [{"centre": [x,y], "radius_m": 2, "count": 30, "reflectivity_db": -12, "seed": 0}],
///  "drive": {"start": [x, y, heading], "start_us": 1640000000000000,
///            "segments": [{"duration_s": 10, "forward_mps": 8, "yaw_rate_rps": 0}]}}
sim::sequence load_scene(const std::string& file, const sim::sensor_profile& sensor,
                         std::uint64_t seed, std::size_t frames) {
  std::ifstream in(file);
  if (!in) throw re::input_error(file, "cannot open");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw re::input_error(file, std::string("not valid JSON: ") + e.what());
  }
  sim::scene world;
  try {
    for (std::size_t i = 0; i < j.value("walls", nlohmann::json::array()).size(); ++i) {
      const auto& w = j["walls"][i];
      const std::string at = file + ": walls[" + std::to_string(i) + "]";
      world.walls.push_back({vec2(w.at("a"), at + ".a"), vec2(w.at("b"), at + ".b"),
                             w.value("reflectivity_db", 0.0), w.value("roughness_m", 0.05),
                             w.value("occludes", true)});
    }
    for (std::size_t i = 0; i < j.value("boxes", nlohmann::json::array()).size(); ++i) {
      const auto& b = j["boxes"][i];
      const std::string at = file + ": boxes[" + std::to_string(i) + "]";
      sim::box x;
      x.centre = vec2(b.at("centre"), at + ".centre");
      x.heading_rad = b.value("heading_rad", 0.0);
      x.length_m = b.value("length_m", 4.5);
      x.width_m = b.value("width_m", 1.8);
      x.reflectivity_db = b.value("reflectivity_db", 3.0);
      if (b.contains("travel")) x.travel = vec2(b["travel"], at + ".travel");
      x.speed_mps = b.value("speed_mps", 0.0);
      world.boxes.push_back(x);
    }
    for (std::size_t i = 0; i < j.value("poles", nlohmann::json::array()).size(); ++i) {
      const auto& p = j["poles"][i];
      world.poles.push_back(
          {vec2(p.at("centre"), file + ": poles[" + std::to_string(i) + "].centre"),
           p.value("radius_m", 0.15), p.value("reflectivity_db", 6.0)});
    }
    for (std::size_t i = 0; i < j.value("clusters", nlohmann::json::array()).size(); ++i) {
      const auto& c = j["clusters"][i];
      world.clusters.push_back(
          {vec2(c.at("centre"), file + ": clusters[" + std::to_string(i) + "].centre"),
           c.value("radius_m", 2.0), c.value("count", 30U), c.value("reflectivity_db", -12.0),
           c.value("seed", std::uint64_t{0})});
    }
    if (!j.contains("drive")) throw re::input_error(file, "missing \"drive\"");
    const auto& d = j["drive"];
    const auto start = d.value("start", std::vector<double>{0.0, 0.0, 0.0});
    if (start.size() != 3)
      throw re::input_error(file + ": drive.start", "expected [x, y, heading]");
    const double step = 0.005;
    std::vector<sim::body_velocity> controls;
    for (const auto& s : d.at("segments")) {
      const double dur = s.at("duration_s").get<double>();
      if (!(dur > 0.0)) throw re::input_error(file + ": drive.segments", "duration_s must be > 0");
      const sim::body_velocity v{s.value("forward_mps", 0.0), s.value("yaw_rate_rps", 0.0)};
      for (double t = 0.0; t < dur - 1e-12; t += step) controls.push_back(v);
    }
    sim::trajectory path({start[0], start[1], start[2]},
                         d.value("start_us", std::int64_t{1640000000000000}), step,
                         std::move(controls));
    return sim::sequence(std::filesystem::path(file).stem().string(), world, std::move(path),
                         sensor, seed, frames);
  } catch (const nlohmann::json::exception& e) {
    throw re::input_error(file, std::string("bad field: ") + e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulate spinning-radar sequences in the Boreas layout"};
  std::string dataset_name = "sim-F2", sequence_sel = "0", out_dir, scene_file, profile_name = "F2";
  std::size_t frames = 0;
  std::uint64_t seed = 1;
  bool list = false, check = false, quiet = false;
  app.add_option("--dataset", dataset_name, "built-in dataset (sim-F1, sim-F2, sim-F1-short, ...)");
  app.add_option("--sequence", sequence_sel, "sequence index or name within the dataset");
  app.add_option("--out", out_dir, "output folder (a sub-folder per sequence)");
  app.add_option("--frames", frames, "write at most this many scans (0 = all)");
  app.add_option("--scene", scene_file, "user scene and drive as JSON instead of a dataset");
  app.add_option("--profile", profile_name, "sensor profile for --scene (F1, F2, oxford)");
  app.add_option("--seed", seed, "seed for --scene");
  app.add_flag("--list", list, "list the datasets and their sequences");
  app.add_flag("--check", check, "read every written scan back and compare");
  app.add_flag("--quiet", quiet, "no progress output");
  CLI11_PARSE(app, argc, argv);
  try {
    if (list) {
      for (const auto& name : sim::dataset_names()) {
        const auto d = sim::dataset(name);
        fmt::print("{}: {}\n", d.name, d.description);
        for (std::size_t k = 0; k < d.sequences.size(); ++k)
          fmt::print("  [{}] {} ({}, {:.0f} m)\n", k, d.sequences[k].spec.name,
                     d.sequences[k].split == sim::split::training ? "training" : "testing",
                     d.sequences[k].spec.drive.length_m);
      }
      return 0;
    }
    if (out_dir.empty()) throw re::input_error("--out", "an output folder is required");
    std::unique_ptr<sim::sequence> seq;
    if (!scene_file.empty()) {
      seq = std::make_unique<sim::sequence>(
          load_scene(scene_file, sim::profile_by_name(profile_name), seed, frames));
    } else {
      const auto d = sim::dataset(dataset_name);
      const sim::dataset_sequence* chosen = nullptr;
      for (std::size_t k = 0; k < d.sequences.size(); ++k)
        if (sequence_sel == std::to_string(k) || sequence_sel == d.sequences[k].spec.name)
          chosen = &d.sequences[k];
      if (chosen == nullptr)
        throw re::input_error("--sequence",
                              "no sequence '" + sequence_sel + "' in " + dataset_name);
      auto spec = chosen->spec;
      spec.max_frames = frames;
      seq = std::make_unique<sim::sequence>(spec);
    }
    const auto root = std::filesystem::path(out_dir) / seq->name();
    std::filesystem::create_directories(root / "radar");
    std::filesystem::create_directories(root / "applanix");
    std::vector<re::io::boreas_pose_record> poses;
    sim::simulated_scan s;
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t total = seq->size();
    std::size_t mismatches = 0;
    while (seq->next(s)) {
      const auto file = root / "radar" / (std::to_string(s.scan.timestamp_us()) + ".png");
      re::io::write_navtech_png(file, s.scan.view());
      if (check) {
        const auto back = re::io::read_navtech_png(file);
        mismatches += back == s.scan ? 0U : 1U;
      }
      auto rec =
          re::io::boreas_record_from_pose({s.truth.timestamp_us, sim::to_enu_pose(s.truth.pose)});
      const Eigen::Vector2d v = sim::to_enu_velocity(s.truth.pose, s.truth.velocity);
      rec.vel_east = v.x();
      rec.vel_north = v.y();
      rec.angvel_z = s.truth.velocity.yaw_rate_rps;  // sensor z is down, as the simulator's world
      poses.push_back(rec);
      if (!quiet && (s.index % 20 == 0 || s.index + 1 == total)) {
        const double el =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        fmt::print("\r{}: scan {}/{} ({:.1f} s)", seq->name(), s.index + 1, total, el);
        std::fflush(stdout);
      }
    }
    re::io::write_boreas_poses(root / "applanix" / "radar_poses.csv", poses);
    if (!quiet) fmt::print("\nwrote {} scans to {}\n", poses.size(), root.string());
    if (check && mismatches > 0) {
      fmt::print(stderr, "{} scans did not read back equal\n", mismatches);
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "simulate: {}\n", e.what());
    return 2;
  }
}
