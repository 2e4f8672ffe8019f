// SPDX-License-Identifier: BSD-3-Clause
// simulate's user scenes: a scene and drive from JSON (also the scene fuzz target's input).
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <radar_extract/error.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/parse_value.hpp>
#include <radar_extract/sim/scene.hpp>
#include <radar_extract/sim/sensor_profile.hpp>
#include <radar_extract/sim/sequence.hpp>
#include <radar_extract/sim/trajectory.hpp>

namespace scene_json {

namespace re = radar_extract;
namespace sim = radar_extract::sim;

inline Eigen::Vector2d vec2(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
    throw re::input_error(where, "expected [x, y]");
  return {j[0].get<double>(), j[1].get<double>()};
}

/// A cluster's point count: a whole number, bounded (each point is a scatterer of every scan).
inline std::uint32_t cluster_count(const nlohmann::json& c, const std::string& where) {
  if (!c.contains("count")) return 30U;
  const auto& n = c["count"];
  if (!n.is_number_integer()) throw re::input_error(where, "expected a whole number");
  const double v = n.get<double>();
  re::check_real(v, where, {.min = 0.0, .max = 100000.0, .max_reason = "scatterers per cluster"});
  return static_cast<std::uint32_t>(v);
}

/// A user drive's longest duration (2 hours = 1.44 M control steps of 5 ms).
inline constexpr re::real_range max_drive_s{
    .min = 0.0, .max = 7200.0, .max_reason = "the drive is sampled every 5 ms up front"};

/// @brief A start time on the profile's side of the Boreas firmware date (2021-09-21), so the
/// Boreas readers infer the profile's own resolution (io::navtech_layout_range_of): the F1
/// resolution (0.0596 m/bin) before it, anything else after it. A scene's explicit `start_us`
/// on the other side is refused by the Boreas writer when simulate writes it.
inline std::int64_t default_start_us(const sim::sensor_profile& sensor) {
  const std::int64_t before = 1620000000000000;  // 2021-05-03 (as sim-F1)
  const std::int64_t after = 1640000000000000;   // 2021-12-20 (as sim-F2)
  const auto r = re::io::navtech_layout_range_of(sensor.bin_count, before);
  return r && std::abs(r->range_resolution - sensor.range_resolution_m) < 1e-9 ? before : after;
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
/// Without "start_us" the drive starts at default_start_us(sensor).
/// `file` names the scene in messages and (its stem) the sequence.
inline sim::sequence scene_from_json(const nlohmann::json& j, const std::string& file,
                                     const sim::sensor_profile& sensor, std::uint64_t seed,
                                     std::size_t frames) {
  if (!j.is_object()) throw re::input_error(file, "expected a JSON object");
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
           c.value("radius_m", 2.0),
           cluster_count(c, file + ": clusters[" + std::to_string(i) + "].count"),
           c.value("reflectivity_db", -12.0), c.value("seed", std::uint64_t{0})});
    }
    if (!j.contains("drive")) throw re::input_error(file, "missing \"drive\"");
    const auto& d = j["drive"];
    const auto start = d.value("start", std::vector<double>{0.0, 0.0, 0.0});
    if (start.size() != 3)
      throw re::input_error(file + ": drive.start", "expected [x, y, heading]");
    const double step = 0.005;
    std::vector<sim::body_velocity> controls;
    double total_s = 0.0;
    for (const auto& s : d.at("segments")) {
      const double dur = s.at("duration_s").get<double>();
      if (!(dur > 0.0)) throw re::input_error(file + ": drive.segments", "duration_s must be > 0");
      // The drive is sampled every 5 ms up front: bound it before allocating.
      total_s =
          re::check_real(total_s + dur, file + ": drive.segments (total duration_s)", max_drive_s);
      const sim::body_velocity v{s.value("forward_mps", 0.0), s.value("yaw_rate_rps", 0.0)};
      for (double t = 0.0; t < dur - 1e-12; t += step) controls.push_back(v);
    }
    sim::trajectory path({start[0], start[1], start[2]},
                         d.value("start_us", default_start_us(sensor)), step, std::move(controls));
    try {
      return sim::sequence(std::filesystem::path(file).stem().string(), world, std::move(path),
                           sensor, seed, frames);
    } catch (const re::input_error& e) {
      throw re::input_error(file, e.what());  // the simulator's checks, named by the file
    }
  } catch (const nlohmann::json::exception& e) {
    throw re::input_error(file, std::string("bad field: ") + e.what());
  }
}

/// Reads a scene file (scene_from_json).
inline sim::sequence load_scene(const std::string& file, const sim::sensor_profile& sensor,
                                std::uint64_t seed, std::size_t frames) {
  std::ifstream in(file);
  if (!in) throw re::input_error(file, "cannot open");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw re::input_error(file, std::string("not valid JSON: ") + e.what());
  }
  return scene_from_json(j, file, sensor, seed, frames);
}

}  // namespace scene_json
