// SPDX-License-Identifier: BSD-3-Clause
// simulate: writes a simulated sequence in the Boreas layout
//   <out>/<sequence>/radar/<timestamp_us>.png and <out>/<sequence>/applanix/radar_poses.csv
// from a built-in dataset (--dataset sim-F2 --sequence 1) or a user scene (--scene file.json).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <radar_extract/eval/dataset_source.hpp>
#include <radar_extract/io/boreas_poses.hpp>
#include <radar_extract/io/boreas_sequence.hpp>
#include <radar_extract/io/interrupt_cleanup.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/parse_value.hpp>
#include <radar_extract/sim/dataset.hpp>
#include <radar_extract/sim/enu_frame.hpp>
#include <radar_extract/sim/sequence.hpp>

#include "program.hpp"
#include "scene_json.hpp"

namespace re = radar_extract;
namespace sim = radar_extract::sim;

namespace {

/// Refuses a sequence folder that holds anything simulate does not write (radar/*.png,
/// applanix/radar_poses.csv): replacing it would lose the user's files.
void check_replaceable(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  if (!fs::exists(root)) return;
  if (!fs::is_directory(root)) throw re::input_error(root.string(), "exists and is not a folder");
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const auto rel = e.path().lexically_relative(root);
    const bool ours = rel == "radar" || rel == "applanix" ||
                      rel == fs::path("applanix") / "radar_poses.csv" ||
                      (rel.parent_path() == "radar" && rel.extension() == ".png");
    if (!ours)
      throw re::input_error(root.string(), "holds " + rel.string() +
                                               ", which simulate did not write; choose another "
                                               "--out or remove it");
  }
}

/// A folder written in full before it replaces the target (removed if never placed). The
/// sequence is written under its own name inside it, so the Boreas writer sees the name its
/// readers will see (a dated folder name decides the range resolution).
struct staging_folder {
  explicit staging_folder(std::filesystem::path p)
      : path(std::move(p)),
        on_interrupt(std::in_place, path, re::io::interrupt_cleanup::kind::folder) {}
  std::filesystem::path path;
  std::optional<re::io::interrupt_cleanup> on_interrupt;  ///< removed on SIGINT/SIGTERM too
  bool placed = false;
  staging_folder(const staging_folder&) = delete;
  staging_folder& operator=(const staging_folder&) = delete;
  ~staging_folder() {
    std::error_code ec;
    if (!placed) std::filesystem::remove_all(path, ec);
  }
  /// Moves `written` (inside the staging folder) to `target`, then removes the staging folder.
  /// An earlier `target` is first moved into the staging folder and goes with it. SIGINT and
  /// SIGTERM wait until both renames are done, so a signal ends the program with either the
  /// earlier sequence in place (before) or the new one (after), never with none.
  void replace(const std::filesystem::path& written, const std::filesystem::path& target) {
    namespace fs = std::filesystem;
    {
      const re::io::interrupt_cleanup::signals_deferred publishing;
      const fs::path earlier = path / ("." + target.filename().string() + ".replaced");
      const bool had_earlier = fs::exists(target);
      if (had_earlier) fs::rename(target, earlier);
      try {
        fs::rename(written, target);
      } catch (const std::exception& failed) {
        if (!had_earlier) throw;
        std::error_code ec;
        fs::rename(earlier, target, ec);  // the earlier sequence goes back in place
        if (!ec) throw;
        // The staging folder now holds the only earlier copy: keep it, even on a signal.
        placed = true;
        on_interrupt.reset();
        throw std::runtime_error(std::string(failed.what()) + "; the earlier sequence could not " +
                                 "be put back (" + ec.message() + ") and is kept at " +
                                 earlier.string());
      }
      placed = true;
    }
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulate spinning-radar sequences in the Boreas layout"};
  std::string dataset_name = "sim-F2", sequence_sel, out_dir, scene_file, profile_name = "F2";
  std::size_t frames = 0;
  std::uint64_t seed = 1;
  bool list = false, check = false, quiet = false;
  app.add_option("--dataset", dataset_name, "built-in dataset (sim-F1, sim-F2, sim-F1-short, ...)");
  app.add_option("--sequence", sequence_sel,
                 "sequence name or index as --list numbers them (default: the first testing one)");
  app.add_option("--out", out_dir, "output folder (a sub-folder per sequence)");
  program::add_count(app, "--frames", frames, radar_extract::any_count,
                     "write at most this many scans (0 = all)");
  app.add_option("--scene", scene_file, "user scene and drive as JSON instead of a dataset");
  app.add_option("--profile", profile_name, "sensor profile for --scene (F1, F2, oxford)");
  program::add_count(app, "--seed", seed, radar_extract::any_count, "seed for --scene");
  app.add_flag("--list", list, "list the datasets and their sequences");
  app.add_flag("--check", check, "read every written scan back and compare");
  app.add_flag("--quiet", quiet, "no progress output");
  return program::run("simulate", app, argc, argv, 2, [&] {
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
      if (std::filesystem::is_directory(scene_file))
        throw re::input_error("--scene " + scene_file, "is a folder; expected a scene JSON file");
      seq = std::make_unique<sim::sequence>(
          scene_json::load_scene(scene_file, sim::profile_by_name(profile_name), seed, frames));
    } else {
      const auto d = sim::dataset(dataset_name);
      // One numbering with odometry and the dataset specs (eval::sim_sequence_index).
      const std::size_t k = sequence_sel.empty() ? re::eval::sim_default_sequence(d)
                                                 : re::eval::sim_sequence_index(d, sequence_sel);
      auto spec = d.sequences[k].spec;
      spec.max_frames = frames;
      seq = std::make_unique<sim::sequence>(spec);
    }
    // The sequence is written into a staging folder and replaces an earlier one only when
    // complete, so a shorter run never leaves stale scans beside its pose file.
    // An --out that names a file, or lies under one, fails here naming it (not deep inside the
    // staging folder's path).
    if (std::filesystem::exists(out_dir) && !std::filesystem::is_directory(out_dir))
      throw re::input_error("--out " + out_dir, "is a file; expected a folder");
    std::error_code made;
    std::filesystem::create_directories(out_dir, made);
    if (made)
      throw re::input_error("--out " + out_dir, "cannot create the folder: " + made.message());
    const auto final_root = std::filesystem::path(out_dir) / seq->name();
    check_replaceable(final_root);
    staging_folder staging{std::filesystem::path(out_dir) /
                           (".simulate.partial-" + std::to_string(::getpid()))};
    const auto root = staging.path / seq->name();
    // The Boreas writer refuses a scan whose resolution its readers would not infer.
    std::optional<re::io::boreas_sequence_writer> writer;
    writer.emplace(root);
    sim::simulated_scan s;
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t total = seq->size();
    std::size_t mismatches = 0;
    while (seq->next(s)) {
      auto rec =
          re::io::boreas_record_from_pose({s.truth.timestamp_us, sim::to_enu_pose(s.truth.pose)});
      const Eigen::Vector2d v = sim::to_enu_velocity(s.truth.pose, s.truth.velocity);
      rec.vel_east = v.x();
      rec.vel_north = v.y();
      rec.angvel_z = s.truth.velocity.yaw_rate_rps;  // sensor z is down, as the simulator's world
      writer->write_frame(s.scan.view(), rec);
      if (check) {
        const auto file = root / "radar" / (std::to_string(s.scan.timestamp_us()) + ".png");
        const auto back = re::io::read_navtech_png(file);
        mismatches += back == s.scan ? 0U : 1U;
      }
      if (!quiet && (s.index % 20 == 0 || s.index + 1 == total)) {
        const double el =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        fmt::print("\r{}: scan {}/{} ({:.1f} s)", seq->name(), s.index + 1, total, el);
        std::fflush(stdout);
      }
    }
    const std::size_t written = writer->frames();
    writer.reset();  // closes the pose file before the folder moves
    staging.replace(root, final_root);
    if (!quiet) fmt::print("\nwrote {} scans to {}\n", written, final_root.string());
    if (check && mismatches > 0) {
      fmt::print(stderr, "{} scans did not read back equal\n", mismatches);
      return 1;
    }
    return 0;
  });
}
