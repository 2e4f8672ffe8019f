// SPDX-License-Identifier: BSD-3-Clause
// evaluate: KITTI odometry metrics of an estimated trajectory against ground truth.
//
//   evaluate --gt FILE --est FILE [--format kitti|tum|boreas] [--plot errors.svg]
//
// kitti : both files are KITTI pose rows (T_world_k), one to one; the devkit procedure exactly.
// tum   : both TUM files; the ground truth is interpolated to the estimate's timestamps.
// boreas: --gt is a Boreas applanix/radar_poses.csv, --est a Boreas benchmark file
//         (timestamp_us + T_k_0); pyboreas' planar (radar) metric, step 4.
// --planar: kitti/tum poses projected onto the plane normal to a body axis, each trajectory
//           relative to its first pose (eval/planar_projection.hpp); --plane-normal auto
//           takes y for a camera that moves along z (KITTI), else z (radar, z-up or z-down).
// --json:   one JSON object on stdout (translation_error_percent, rotation_error_deg_per_m,
//           rotation_error_rad_per_m, segments, poses, ...) instead of the text report.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <radar_extract/eval/kitti_metrics.hpp>
#include <radar_extract/eval/planar_projection.hpp>
#include <radar_extract/eval/pyboreas_metrics.hpp>
#include <radar_extract/eval/svg_plot.hpp>
#include <radar_extract/eval/trajectory_interpolation.hpp>
#include <radar_extract/eval/trajectory_plot.hpp>
#include <radar_extract/io/boreas_benchmark_poses.hpp>
#include <radar_extract/io/boreas_poses.hpp>
#include <radar_extract/io/interrupt_cleanup.hpp>
#include <radar_extract/io/kitti_poses.hpp>
#include <radar_extract/io/output_paths.hpp>
#include <radar_extract/io/staged_file.hpp>
#include <radar_extract/io/tum_poses.hpp>

#include "program.hpp"

namespace eval = radar_extract::eval;
namespace io = radar_extract::io;
using radar_extract::stamped_pose;
using radar_extract::trajectory;

namespace {

trajectory from_isometries(const std::vector<Eigen::Isometry3d>& poses) {
  trajectory t;
  for (std::size_t i = 0; i < poses.size(); ++i)
    t.push_back(stamped_pose{static_cast<std::int64_t>(i), poses[i]});
  return t;
}

/// `t`, unless it holds no pose (an empty file, or only comments): refused naming the file.
template <class Poses>
Poses with_poses(Poses t, const std::string& file) {
  if (t.empty()) throw radar_extract::input_error(file, "holds no poses");
  return t;
}

/// The estimate poses inside the ground truth's time span, and the ground truth there; an
/// estimate wholly outside that span is refused (nothing would be measured).
void align_by_time(const trajectory& gt, trajectory& est, trajectory& gt_at_est,
                   const std::string& est_file) {
  trajectory kept;
  std::vector<std::int64_t> times;
  for (const auto& p : est)
    if (!gt.empty() && p.timestamp_us >= gt.front().timestamp_us &&
        p.timestamp_us <= gt.back().timestamp_us) {
      kept.push_back(p);
      times.push_back(p.timestamp_us);
    }
  if (kept.empty())
    throw radar_extract::input_error(est_file, "none of its " + std::to_string(est.size()) +
                                                   " poses lies in the ground truth's time span (" +
                                                   std::to_string(gt.front().timestamp_us) +
                                                   " to " + std::to_string(gt.back().timestamp_us) +
                                                   " us)");
  if (kept.size() < est.size())
    fmt::print(stderr, "evaluate: {} estimate poses outside the ground truth's time span dropped\n",
               est.size() - kept.size());
  est = std::move(kept);
  gt_at_est = eval::interpolate(gt, times);
}

/// A TUM trajectory whose times increase (interpolation needs it); a repeated or earlier time
/// is refused naming file:line (the reader numbers data lines after comments and blanks).
trajectory read_increasing_tum(const std::string& file) {
  trajectory t = with_poses(io::read_tum_poses(std::filesystem::path(file)), file);
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i].timestamp_us > t[i - 1].timestamp_us) continue;
    std::ifstream in(file);
    std::string line;
    std::size_t number = 0, data = 0;
    while (std::getline(in, line)) {
      ++number;
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      if (data++ == i) break;
    }
    throw radar_extract::input_error(radar_extract::file_line(file, number),
                                     "time " + std::to_string(t[i].timestamp_us) +
                                         " us is not after the previous pose's " +
                                         std::to_string(t[i - 1].timestamp_us) + " us");
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"KITTI odometry metrics (t_err %, r_err deg/m) of an estimate against ground truth"};
  std::string gt_file, est_file, format = "kitti", plot_file, path_plot_file, normal_name = "auto";
  std::size_t step = 0;
  bool planar = false, double_precision = false, json = false;
  double expect_t = std::nan(""), expect_r = std::nan(""), tolerance = 1e-6;
  app.add_option("--gt", gt_file, "ground-truth trajectory file")->required();
  app.add_option("--est", est_file, "estimated trajectory file")->required();
  app.add_option("--format", format, "kitti | tum | boreas")
      ->check(CLI::IsMember({"kitti", "tum", "boreas"}));
  app.add_option("--plot", plot_file, "write errors vs segment length to this SVG");
  app.add_option("--trajectory-plot", path_plot_file, "write the x-y paths to this SVG");
  program::add_count(app, "--step", step, {.min = 1}, "first-frame step (default: 10; boreas: 4)");
  app.add_flag("--planar", planar, "evaluate the SE(2) projections of the poses");
  app.add_option("--plane-normal", normal_name,
                 "--planar: body axis normal to the plane of motion (auto, x, y, z)")
      ->check(CLI::IsMember({"auto", "x", "y", "z"}));
  app.add_flag("--json", json, "print the result as one JSON object (for scripts)");
  app.add_flag("--double", double_precision, "double arithmetic instead of the devkit's floats");
  program::add_real(app, "--expect-t", expect_t, radar_extract::non_negative,
                    "check: expected mean t_err/L (ratio); exit 1 if off");
  program::add_real(app, "--expect-r", expect_r, radar_extract::non_negative,
                    "check: expected mean r_err/L (rad/m); exit 1 if off");
  program::add_real(app, "--tolerance", tolerance, radar_extract::non_negative,
                    "absolute tolerance of the checks (default 1e-6)");

  return program::run("evaluate", app, argc, argv, 1, [&] {
    // Plots never overwrite the trajectories read or each other.
    io::check_output_paths({{"--gt", gt_file}, {"--est", est_file}},
                           {{"--plot", plot_file}, {"--trajectory-plot", path_plot_file}});
    std::optional<io::staged_file> plot_out, path_plot_out;
    if (!plot_file.empty()) plot_out.emplace(plot_file);
    if (!path_plot_file.empty()) path_plot_out.emplace(path_plot_file);
    trajectory gt, est;
    eval::kitti_result r;
    std::string plane;  // the normal used by --planar (kitti, tum)
    if (format == "boreas") {
      for (const auto& rec :
           with_poses(io::read_boreas_poses(std::filesystem::path(gt_file)), gt_file))
        gt.push_back(rec.to_stamped_pose(true));
      trajectory raw =
          with_poses(io::read_boreas_benchmark_poses(std::filesystem::path(est_file)), est_file);
      for (auto& p : raw) p.pose = p.pose.inverse();  // T_k_0 -> T_0_k
      trajectory gt_at;
      align_by_time(gt, raw, gt_at, est_file);
      gt = std::move(gt_at);
      est = std::move(raw);
      eval::pyboreas_options o;
      o.step_frames = step;
      r = eval::pyboreas_errors(gt, est, o);
    } else {
      if (format == "kitti") {
        gt = from_isometries(
            with_poses(io::read_kitti_poses(std::filesystem::path(gt_file)), gt_file));
        est = from_isometries(
            with_poses(io::read_kitti_poses(std::filesystem::path(est_file)), est_file));
      } else {
        const trajectory g = read_increasing_tum(gt_file);
        est = read_increasing_tum(est_file);
        align_by_time(g, est, gt, est_file);
      }
      eval::kitti_options o;
      if (step != 0) o.step_frames = step;
      if (double_precision) o.arithmetic = eval::kitti_arithmetic::double_precision;
      if (planar) {
        const auto normal =
            eval::resolve_plane_normal(eval::parse_plane_normal(normal_name, "--plane-normal"), gt);
        plane = eval::to_string(normal);
        r = eval::kitti_errors_planar(gt, est, o, normal);
      } else {
        r = eval::kitti_errors(gt, est, o);
      }
    }
    if (json) {
      nlohmann::json j;
      j["format"] = format;
      j["poses"] = gt.size();
      j["segments"] = r.segments.size();
      if (!plane.empty()) j["plane_normal"] = plane;
      if (r.empty()) {
        j["translation_error_percent"] = nullptr;
        j["rotation_error_deg_per_m"] = nullptr;
        j["rotation_error_rad_per_m"] = nullptr;
      } else {
        j["translation_error_percent"] = r.translation_percent();
        j["rotation_error_deg_per_m"] = r.rotation_deg_per_m();
        j["rotation_error_rad_per_m"] = r.rotation_error;
      }
      fmt::print("{}\n", j.dump());
    } else {
      fmt::print("poses:    {}\n", gt.size());
      fmt::print("segments: {}\n", r.segments.size());
      if (!plane.empty()) fmt::print("plane:    normal to body axis {}\n", plane);
    }
    if (r.empty()) {
      fmt::print(stderr, "evaluate: no segment of 100 m or more: the trajectory is too short\n");
      return 2;
    }
    // In --json mode stdout holds only the JSON object; the notes go to stderr.
    std::FILE* const text = json ? stderr : stdout;
    if (!json) {
      fmt::print("t_err:    {:.6f} %   (mean t_err/L = {:.6f})\n", r.translation_percent(),
                 r.translation_error);
      fmt::print("r_err:    {:.6f} deg/m   ({:.4f} 1e-3 deg/m, {:.6f} rad/m)\n",
                 r.rotation_deg_per_m(), 1000.0 * r.rotation_deg_per_m(), r.rotation_error);
      fmt::print(
          "\n| length [m] | segments | t_err [%] | r_err [1e-3 deg/m] |\n|---|---|---|---|\n");
    }
    const auto by_length = eval::errors_by_length(r);
    eval::plot_series t_series, r_series;
    t_series.label = "t_err [%]";
    r_series.label = "r_err [1e-3 deg/m]";
    t_series.markers = r_series.markers = true;
    for (const auto& b : by_length) {
      const double t = 100.0 * b.translation_error,
                   q = 1000.0 * b.rotation_error * 180.0 / std::numbers::pi;
      if (!json) fmt::print("| {:.0f} | {} | {:.4f} | {:.4f} |\n", b.key, b.count, t, q);
      t_series.x.push_back(b.key);
      t_series.y.push_back(t);
      r_series.x.push_back(b.key);
      r_series.y.push_back(q);
    }
    if (!plot_file.empty()) {
      eval::line_plot p;
      p.title(fmt::format("t_err {:.3f} %, r_err {:.3f} 1e-3 deg/m", r.translation_percent(),
                          1000.0 * r.rotation_deg_per_m()))
          .x_label("segment length [m]")
          .y_label("error");
      p.add(t_series).add(r_series);
      p.save(plot_out->path());
    }
    if (!path_plot_file.empty()) {
      // KITTI camera frames are y-down: plot the x-z plane there.
      trajectory g = gt, e = est;
      if (format == "kitti")
        for (auto* t : {&g, &e})
          for (auto& p : *t) {
            const Eigen::Vector3d v = p.pose.translation();
            p.pose.translation() = Eigen::Vector3d(v.x(), v.z(), 0.0);
          }
      eval::trajectory_plot(g, {{"estimate", e}}, "trajectory").save(path_plot_out->path());
    }
    {
      // Both plots are published together: a SIGINT or SIGTERM between the two renames is
      // acted on after the second, so a signal leaves both old or both new.
      const radar_extract::io::interrupt_cleanup::signals_deferred publishing;
      if (plot_out) plot_out->commit();
      if (path_plot_out) path_plot_out->commit();
    }
    if (plot_out) fmt::print(text, "\nwrote {}\n", plot_file);
    if (path_plot_out) fmt::print(text, "wrote {}\n", path_plot_file);
    bool ok = true;
    if (std::isfinite(expect_t) && std::abs(r.translation_error - expect_t) > tolerance) {
      fmt::print(stderr, "CHECK FAILED: t_err/L {:.9f} expected {:.9f} +- {}\n",
                 r.translation_error, expect_t, tolerance);
      ok = false;
    }
    if (std::isfinite(expect_r) && std::abs(r.rotation_error - expect_r) > tolerance) {
      fmt::print(stderr, "CHECK FAILED: r_err/L {:.9f} rad/m expected {:.9f} +- {}\n",
                 r.rotation_error, expect_r, tolerance);
      ok = false;
    }
    if (std::isfinite(expect_t) || std::isfinite(expect_r))
      fmt::print(text, "{}\n", ok ? "checks passed" : "checks FAILED");
    return ok ? 0 : 1;
  });
}
