// SPDX-License-Identifier: BSD-3-Clause
// compare_extractors: the paper's Table I on simulated or real data.
//
//   compare_extractors [--dataset sim-F2|sim-F1|...|boreas:DIR] [--extractors all|a,b,...]
//                      [--preset auto|paper-F1|paper-F2|defaults] [--param NAME.KEY=VALUE ...]
//                      [--split testing|training|all] [--max-frames N] [--out DIR]
//
// Every scan is produced (or read) once and fed to every extractor, each with its own
// continuous-time ICP odometry. Per extractor and sequence: KITTI t_err (%) and r_err
// (1e-3 deg/m) with pyboreas' planar radar metric (step 4 scans, lengths 100..800 m), the
// extraction runtime per scan and the points per scan. Writes DIR/report.md, DIR/report.csv,
// DIR/t_err.svg, DIR/runtime.svg, DIR/<sequence>_paths.svg and one TUM file per run.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <radar_extract/eval/comparison_table.hpp>
#include <radar_extract/eval/pyboreas_metrics.hpp>
#include <radar_extract/eval/runtime_statistics.hpp>
#include <radar_extract/eval/summary_statistics.hpp>
#include <radar_extract/eval/trajectory_plot.hpp>
#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/io/boreas_sequence.hpp>
#include <radar_extract/io/tum_poses.hpp>
#include <radar_extract/odometry/pipeline.hpp>
#include <radar_extract/sim/dataset.hpp>
#include <radar_extract/sim/sequence.hpp>

#include "program.hpp"

namespace eval = radar_extract::eval;
namespace ex = radar_extract::extractors;
namespace io = radar_extract::io;
namespace odo = radar_extract::odometry;
namespace sim = radar_extract::sim;
using radar_extract::point_cloud;
using radar_extract::polar_scan;
using radar_extract::se2;
using radar_extract::stamped_pose;
using radar_extract::trajectory;

namespace {

/// One scan from any source: the scan and, when known, its ground-truth planar pose.
struct frame {
  polar_scan<std::uint8_t> scan;
  std::optional<se2> truth;
};

/// A source of frames: a simulated sequence or a Boreas folder.
class frame_source {
 public:
  virtual ~frame_source() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual std::size_t size() const = 0;
  virtual bool next(frame& f) = 0;
};

class sim_source final : public frame_source {
 public:
  explicit sim_source(sim::sequence_spec spec) : seq_(std::move(spec)) {}
  [[nodiscard]] std::string name() const override { return seq_.spec().name; }
  [[nodiscard]] std::size_t size() const override { return seq_.size(); }
  bool next(frame& f) override {
    if (!seq_.next(buf_)) return false;
    std::swap(f.scan, buf_.scan);
    f.truth = buf_.truth.pose;
    return true;
  }

 private:
  sim::sequence seq_;
  sim::simulated_scan buf_;
};

class boreas_source final : public frame_source {
 public:
  explicit boreas_source(const std::filesystem::path& dir)
      : seq_(dir), name_(dir.filename().string()) {}
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] std::size_t size() const override { return seq_.size(); }
  bool next(frame& f) override {
    if (!seq_.next(f.scan)) return false;
    const auto gt = seq_.ground_truth_at(f.scan.timestamp_us());
    f.truth.reset();
    if (gt) f.truth = se2::from_se3(gt->planar_pose());
    return true;
  }
  [[nodiscard]] double resolution() const noexcept { return seq_.date_range_resolution(); }

 private:
  io::boreas_sequence seq_;
  std::string name_;
};

/// One extractor's run over one sequence.
struct run {
  std::string extractor;
  ex::any_extractor x;                                         // extraction-only mode
  std::unique_ptr<odo::pipeline<ex::any_extractor>> odometry;  // extractor -> ct_icp
  eval::runtime_statistics extract_time;
  std::vector<double> points;
  std::size_t flagged = 0;
  trajectory estimate, truth;  // at the frames that have ground truth
};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = s.find(',', start);
    const std::string item =
        s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!item.empty()) out.push_back(item);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Compare point-cloud extractors through radar odometry (the paper's Table I)"};
  std::string dataset = "sim-F2", extractor_list = "all", preset = "auto", split = "testing";
  std::string out_dir = "compare_extractors_out";
  std::vector<std::string> params;
  std::size_t max_frames = 0;
  bool quiet = false, no_odometry = false;
  app.add_option("--dataset", dataset,
                 "sim-F1, sim-F2, sim-F1-short, sim-F2-short, sim-oxford, or boreas:DIR (a "
                 "sequence folder or a folder of them)");
  app.add_option("--extractors", extractor_list, "comma-separated registry names, or 'all'");
  app.add_option("--preset", preset,
                 "auto (paper-F1/F2 from the dataset), paper-F1, paper-F2, defaults");
  app.add_option("--param", params, "NAME.KEY=VALUE: a parameter of one extractor (repeatable)");
  app.add_option("--split", split, "simulated datasets: testing, training or all")
      ->check(CLI::IsMember({"testing", "training", "all"}));
  program::add_count(app, "--max-frames", max_frames, radar_extract::any_count,
                     "stop each sequence after this many scans (0 = all)");
  app.add_option("--out", out_dir, "output folder");
  app.add_flag("--quiet", quiet, "no progress lines");
  app.add_flag("--no-odometry", no_odometry, "extraction only: runtime and points, no drift");
  return program::run("compare_extractors", app, argc, argv, 1, [&] {
    // ---- sources
    std::vector<std::unique_ptr<frame_source>> sources;
    std::string dataset_preset = "defaults";
    if (dataset.rfind("boreas:", 0) == 0) {
      const std::filesystem::path dir = dataset.substr(7);
      std::vector<std::filesystem::path> folders;
      if (std::filesystem::is_directory(dir / "radar")) {
        folders.push_back(dir);
      } else if (std::filesystem::is_directory(dir)) {
        for (const auto& e : std::filesystem::directory_iterator(dir))
          if (std::filesystem::is_directory(e.path() / "radar")) folders.push_back(e.path());
        std::sort(folders.begin(), folders.end());
      }
      if (folders.empty())
        throw radar_extract::input_error(dir.string(), "no Boreas sequence folder (radar/) found");
      for (const auto& f : folders) {
        auto s = std::make_unique<boreas_source>(f);
        dataset_preset = s->resolution() > 0.05 ? "paper-F1" : "paper-F2";  // firmware by date
        sources.push_back(std::move(s));
      }
    } else {
      const sim::dataset_info info = sim::dataset(dataset);
      dataset_preset = dataset.find("F1") != std::string::npos   ? "paper-F1"
                       : dataset.find("F2") != std::string::npos ? "paper-F2"
                                                                 : "defaults";
      for (const auto& q : info.sequences) {
        const bool want = split == "all" ||
                          (split == "testing" && q.split == sim::split::testing) ||
                          (split == "training" && q.split == sim::split::training);
        if (want) sources.push_back(std::make_unique<sim_source>(q.spec));
      }
      if (sources.empty())
        throw radar_extract::input_error("--split " + split, "no such sequences in " + dataset);
    }
    const std::string used_preset = preset == "auto" ? dataset_preset : preset;

    // ---- extractors and their parameters
    const auto& reg = ex::registry::builtin();
    const std::vector<std::string> names =
        extractor_list == "all" ? reg.names() : split_list(extractor_list);
    if (names.empty())
      throw radar_extract::input_error(
          "--extractors '" + extractor_list + "'",
          "names no extractor; give 'all' or some of: " + ex::join_names(reg.names()));
    for (std::size_t i = 0; i < names.size(); ++i)
      if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) !=
          names.begin() + static_cast<std::ptrdiff_t>(i))
        throw radar_extract::input_error("--extractors " + extractor_list,
                                         "names '" + names[i] + "' twice");
    std::map<std::string, ex::parameter_map> per_extractor;
    for (const auto& p : params) {
      const auto dot = p.find('.'), eq = p.find('=');
      if (dot == std::string::npos || eq == std::string::npos || dot > eq)
        throw radar_extract::input_error("--param " + p, "expected NAME.KEY=VALUE");
      per_extractor[p.substr(0, dot)].emplace_back(p.substr(dot + 1, eq - dot - 1),
                                                   p.substr(eq + 1));
    }
    for (const auto& [n, kv] : per_extractor)
      if (std::find(names.begin(), names.end(), n) == names.end())
        throw radar_extract::input_error("--param " + n + ".*",
                                         "extractor '" + n + "' is not being run");
    for (const auto& n : names) (void)reg.make(n, used_preset, per_extractor[n]);  // validate early

    std::filesystem::create_directories(out_dir);
    fmt::print("compare_extractors: dataset {}, preset {}, {} sequence(s), {} extractor(s)\n",
               dataset, used_preset, sources.size(), names.size());

    std::vector<std::string> seq_names;
    for (const auto& s : sources) seq_names.push_back(s->name());
    std::map<std::string, eval::comparison_row> rows;
    std::map<std::string, std::vector<double>> all_ms, all_points;
    for (const auto& n : names) {
      auto& r = rows[n];
      r.extractor = n;
      r.parameters = used_preset;
      for (const auto& [k, v] : per_extractor[n]) r.parameters += " " + k + "=" + v;
    }

    for (std::size_t si = 0; si < sources.size(); ++si) {
      auto& src = *sources[si];
      const std::size_t total = max_frames ? std::min(max_frames, src.size()) : src.size();
      std::vector<run> runs(names.size());
      for (std::size_t e = 0; e < names.size(); ++e) {
        runs[e].extractor = names[e];
        runs[e].x = reg.make(names[e], used_preset, per_extractor[names[e]]);
        runs[e].odometry = std::make_unique<odo::pipeline<ex::any_extractor>>(runs[e].x);
      }
      frame f;
      point_cloud cloud;
      const auto t0 = std::chrono::steady_clock::now();
      for (std::size_t k = 0; k < total && src.next(f); ++k) {
        for (auto& r : runs) {
          if (no_odometry) {
            cloud.clear();
            cloud.scan_timestamp_us = f.scan.timestamp_us();
            r.extract_time.time([&] { r.x.extract(f.scan.view(), cloud); });
            r.points.push_back(static_cast<double>(cloud.size()));
            continue;
          }
          const odo::scan_result res = r.odometry->process(f.scan.view());
          r.extract_time.add_ms(res.times.extract_ms);
          r.points.push_back(static_cast<double>(r.odometry->last_cloud().size()));
          if (res.status != odo::scan_status::ok && res.status != odo::scan_status::first_scan)
            ++r.flagged;
          if (f.truth) {
            r.estimate.push_back(stamped_pose{res.timestamp_us, res.pose.to_se3()});
            r.truth.push_back(stamped_pose{res.timestamp_us, f.truth->to_se3()});
          }
        }
        if (!quiet && ((k + 1) % 25 == 0 || k + 1 == total)) {
          const double s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          fmt::print(stderr, "[{}] scan {}/{}  {:.1f} s\n", src.name(), k + 1, total, s);
        }
      }
      // ---- per-sequence metrics
      std::vector<std::pair<std::string, trajectory>> paths;
      for (auto& r : runs) {
        auto& row = rows[r.extractor];
        const eval::kitti_result m = eval::pyboreas_errors(r.truth, r.estimate);
        const double nan = std::numeric_limits<double>::quiet_NaN();
        row.t_percent.push_back(m.empty() ? nan : m.translation_percent());
        row.r_milli_deg_m.push_back(m.empty() ? nan : 1000.0 * m.rotation_deg_per_m());
        row.flagged_scans += r.flagged;
        all_ms[r.extractor].insert(all_ms[r.extractor].end(), r.extract_time.durations_ms().begin(),
                                   r.extract_time.durations_ms().end());
        all_points[r.extractor].insert(all_points[r.extractor].end(), r.points.begin(),
                                       r.points.end());
        if (no_odometry)
          fmt::print("  {:<8} {}: {:.3f} ms/scan (median {:.3f}, p95 {:.3f})  {:.0f} points\n",
                     r.extractor, src.name(), r.extract_time.summary_ms().mean,
                     r.extract_time.summary_ms().median, r.extract_time.summary_ms().p95,
                     eval::summarize(r.points).mean);
        else if (m.empty())
          fmt::print("  {:<8} {}: too short for a 100 m segment ({} scans with ground truth)\n",
                     r.extractor, src.name(), r.truth.size());
        else
          fmt::print(
              "  {:<8} {}: t_err {:.3f} %  r_err {:.3f} 1e-3 deg/m  {:.3f} ms/scan  {:.0f} points  "
              "{} flagged\n",
              r.extractor, src.name(), m.translation_percent(), 1000.0 * m.rotation_deg_per_m(),
              r.extract_time.summary_ms().mean, eval::summarize(r.points).mean, r.flagged);
        if (no_odometry) continue;
        io::write_tum_poses(
            std::filesystem::path(out_dir) / (src.name() + "_" + r.extractor + ".tum"), r.estimate);
        paths.emplace_back(r.extractor, r.estimate);
      }
      if (!runs.empty() && !runs.front().truth.empty())
        eval::trajectory_plot(runs.front().truth, paths, src.name())
            .save(std::filesystem::path(out_dir) / (src.name() + "_paths.svg"));
    }

    eval::comparison_table table(dataset, seq_names);
    for (const auto& n : names) {
      auto row = rows[n];
      row.runtime_ms = eval::summarize(all_ms[n]);
      row.points = eval::summarize(all_points[n]);
      table.add(std::move(row));
    }
    const std::filesystem::path out = out_dir;
    const std::string md =
        "# Extractor comparison: " + dataset + "\n\nPreset `" + used_preset +
        "`; KITTI metric, pyboreas planar flavour (lengths 100..800 m, step 4 scans), "
        "mean over sequences. Runtime: extraction only, single thread, ms per scan.\n\n" +
        table.to_markdown();
    eval::detail::write_text_file(out / "report.md", md);
    eval::detail::write_text_file(out / "report.csv", table.to_csv());
    table.t_err_chart().save(out / "t_err.svg");
    table.runtime_chart().save(out / "runtime.svg");
    fmt::print("\n{}\nwrote {}/report.md, report.csv, t_err.svg, runtime.svg\n",
               table.to_markdown(), out_dir);
    return 0;
  });
}
