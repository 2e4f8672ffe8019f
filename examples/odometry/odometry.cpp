// SPDX-License-Identifier: BSD-3-Clause
// Radar odometry over a sequence: one extractor (by registry name) feeds the continuous-time
// ICP; writes the trajectory (TUM, KITTI or Boreas-benchmark) and an SVG plot over the ground
// truth, and prints the KITTI translational / rotational errors when ground truth exists.
//
//   odometry --dataset oxford:DIR|boreas:DIR|radiate:DIR|sim-NAME[/SEQ] --extractor NAME
//            [--preset auto|paper-F1|paper-F2|defaults] [--param KEY=VALUE ...] --out FILE
//            [--format tum|kitti|boreas] [--plot FILE.svg]
//
// The dataset is resolved by eval::open_sequence (eval/dataset_source.hpp), as in every
// program. --param keys go to the extractor, except `icp.KEY` (odometry settings, see
// odometry/settings_parameters.hpp), `sim.KEY` (speed_mps, length_m and sequence for simulated
// datasets: a name or an index as `simulate --list` numbers them; max_frames for any dataset)
// and `io.KEY` (range_offset, range_resolution: override the range of a bin of recorded scans,
// any layout). --preset auto takes the sequence's own (io::auto_preset).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/dataset_source.hpp>
#include <radar_extract/eval/kitti_metrics.hpp>
#include <radar_extract/eval/oxford_ground_truth.hpp>
#include <radar_extract/eval/trajectory_plot.hpp>
#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/io/interrupt_cleanup.hpp>
#include <radar_extract/io/output_paths.hpp>
#include <radar_extract/io/staged_file.hpp>
#include <radar_extract/odometry/pipeline.hpp>
#include <radar_extract/odometry/settings_parameters.hpp>
#include <radar_extract/odometry/trajectory_output.hpp>
#include <radar_extract/parse_value.hpp>
#include <radar_extract/sim/sensor_profile.hpp>

#include "io_parameters.hpp"
#include "program.hpp"

namespace re = radar_extract;
namespace odo = radar_extract::odometry;

int main(int argc, char** argv) {
  CLI::App app{"Radar odometry: an extractor + continuous-time ICP over a sequence"};
  std::string dataset, extractor, preset, out, format = "tum", plot;
  std::string gt_instant = "radar_timestamp";
  std::vector<std::string> params;
  std::optional<double> max_kitti_percent, max_end_heading_error_deg;
  std::vector<double> reference_end_headings_deg;
  bool quiet = false, per_scan = false, skip_bad_scans = false;
  app.add_option("--dataset", dataset, std::string(re::io::dataset_spec_forms))->required();
  app.add_option("--extractor", extractor, "registry name (kstrong, ca, cfear, ...)")->required();
  app.add_option("--preset", preset,
                 "auto (from the sequence's layout) | paper-F1 | paper-F2 | defaults (default)");
  app.add_option("--param", params, "KEY=VALUE (extractor), icp.KEY=VALUE, sim.KEY=VALUE");
  app.footer("Odometry settings (--param icp.KEY=VALUE):\n" + odo::settings_help("icp.") +
             "\nDataset settings (--param sim.KEY=VALUE):\n" +
             re::parameter_help(re::eval::dataset_options::parameters(),
                                re::eval::dataset_options{}, "sim."));
  app.add_option("--out", out, "trajectory file to write")->required();
  app.add_option("--format", format, "tum | kitti | boreas")
      ->check(CLI::IsMember({"tum", "kitti", "boreas"}));
  app.add_option("--plot", plot, "SVG of the estimate over the ground truth");
  program::add_real(app, "--max-kitti-percent", max_kitti_percent, re::positive,
                    "exit non-zero if the KITTI translational error exceeds this (checks)");
  program::add_real(app, "--max-end-heading-error-deg", max_end_heading_error_deg, re::positive,
                    "exit non-zero if the end heading (in the first frame) is farther than this "
                    "from the ground truth's (checks)");
  app.add_option_function<std::vector<std::string>>(
      "--reference-end-heading-deg",
      [&](const std::vector<std::string>& texts) {
        for (const auto& t : texts)
          reference_end_headings_deg.push_back(
              re::parse_real(t, "--reference-end-heading-deg", {.min = -180.0, .max = 180.0}));
      },
      "another reference for the end heading (deg, in the first frame), e.g. an independent "
      "registration of the first and last scans (repeatable): --max-end-heading-error-deg then "
      "bounds the distance to the nearest of these and the ground truth's");
  app.add_option("--ground-truth-instant", gt_instant,
                 "Oxford: the instant a ground-truth row holds: radar_timestamp (the SDK's join, "
                 "default) | source_timestamp (the row's own mid-sweep stamp, interpolated at "
                 "the scans; docs/oxford_ground_truth.md)");
  app.add_flag("--skip-bad-scans", skip_bad_scans,
               "skip a scan that cannot be read (reported) instead of stopping");
  app.add_flag("--quiet", quiet, "no progress lines");
  app.add_flag("--per-scan", per_scan,
               "one line per scan: status, points (extracted, used by the ICP), matches, "
               "iterations, twist, frame error");
  return program::run("odometry", app, argc, argv, 2, [&] {
    re::extractors::parameter_map extractor_params;
    odo::ct_icp::settings icp;
    re::eval::dataset_options so;
    const auto sim_parameters = re::eval::dataset_options::parameters();
    bool sim_only = false;  // a sim.* setting that only a simulated dataset has
    for (const auto& kv : re::extractors::parse_key_values(params)) {
      const auto& [key, value] = kv;
      if (key.rfind("icp.", 0) == 0) {
        odo::apply_parameter(icp, key.substr(4), value, "--param " + key);
      } else if (key.rfind("sim.", 0) == 0) {
        const std::string k = key.substr(4);
        re::set_parameter(sim_parameters, so, k, value, "--param " + key);
        sim_only = sim_only || re::eval::dataset_options::simulated_only(k);
      } else if (key.rfind("io.", 0) == 0) {
        program::apply_io_parameter(so.io, key.substr(3), value);
      } else {
        extractor_params.push_back(kv);
      }
    }
    const auto fmt_out = odo::parse_trajectory_format(format, "--format");
    const re::io::dataset_spec spec = re::io::parse_dataset_spec(dataset);
    if (sim_only && spec.kind != re::io::dataset_kind::simulated)
      throw re::input_error("--param sim.speed_mps / sim.length_m / sim.sequence",
                            "apply to simulated datasets only (--dataset " + dataset + ")");
    // A bad extractor, preset or parameter fails before the dataset is opened.
    (void)re::extractors::make_extractor(extractor, preset == "auto" ? "defaults" : preset,
                                         extractor_params);
    // Outputs never overwrite the dataset or each other; both are opened (staged) before the
    // run, so a bad output path fails at once, not after the last scan.
    re::io::check_output_paths({{"--dataset", spec.folder}}, {{"--out", out}, {"--plot", plot}});
    re::io::staged_file out_file(out);
    std::optional<re::io::staged_file> plot_file;
    if (!plot.empty()) plot_file.emplace(plot);
    re::eval::frame_sequence src = re::eval::open_sequence(spec, so);
    const std::string used_preset = preset == "auto" ? src.preset() : preset;
    // An explicit choice of how the Oxford rows meet the scans; the default is the SDK's.
    std::optional<re::trajectory> retimed_gt;
    if (const auto instant = re::eval::parse_oxford_instant(gt_instant, "--ground-truth-instant");
        instant != re::eval::oxford_instant::radar_timestamp) {
      if (src.kind() != re::io::dataset_kind::oxford || src.recorded() == nullptr)
        throw re::input_error("--ground-truth-instant", "applies to Oxford sequences only");
      const auto csv = src.recorded()->folder() / "gt" / "radar_odometry.csv";
      retimed_gt = re::eval::oxford_ground_truth_at(
          re::io::read_oxford_odometry(csv), src.recorded()->timestamps(), instant, csv.string());
      fmt::print("ground truth: rows at their source_timestamp, interpolated at the scans\n");
    }
    if (icp.association.beam_covariance) {
      // The beam model's numbers come from the sensor, which the point cloud does not carry: a
      // simulated sequence's profile, else the Navtech radars' 1.8 deg beam (Oxford, Boreas and
      // RADIATE all record Navtech scans; the simulator's default profile models them), and
      // the range bin of the scans as read.
      auto& a = icp.association;
      if (a.beam_width_deg == 0.0)
        a.beam_width_deg = src.simulated() != nullptr ? src.simulated()->sensor().beam_width_deg
                                                      : re::sim::sensor_profile{}.beam_width_deg;
      if (a.beam_range_sigma_m == 0.0) a.beam_range_sigma_m = src.range_resolution();
      fmt::print("beam model: {:.3g} deg beam, {:.4g} m along the ray, {:.3g} m floor\n",
                 a.beam_width_deg, a.beam_range_sigma_m, a.beam_floor_m);
    }
    const auto x = re::extractors::make_extractor(extractor, used_preset, extractor_params);
    odo::pipeline<re::extractors::any_extractor> odometry(x, icp);

    fmt::print("odometry: {} with {} ({}), {} scans, {} bins at {:.5g} m/bin\n", src.name(),
               extractor, used_preset.empty() ? "defaults" : used_preset, src.size(),
               src.bin_count(), src.range_resolution());
    re::eval::source_frame frame;
    const re::polar_scan<std::uint8_t>& scan = frame.scan;
    std::optional<re::stamped_pose> gt_pose;
    re::trajectory gt, est_with_gt;
    std::size_t k = 0, flagged = 0, capped = 0, skipped = 0, points_extracted = 0, points_used = 0;
    // Completed work survives a failure or an interrupted run: the trajectory so far is kept in
    // OUT.partial (every 100 scans and on failure), removed once OUT is complete.
    const std::string partial = out + ".partial";
    const auto save_partial = [&] {
      re::io::staged_file f(partial);
      odo::write_trajectory(f.path(), odometry.results(), fmt_out);
      f.commit();
    };
    double total_ms = 0.0, extract_ms = 0.0, assoc_ms = 0.0, solve_ms = 0.0, search_ms = 0.0;
    // The error to stop with: it says how far the run got and where that work is.
    const auto failure = [&](const std::exception& e, const std::string& hint) {
      std::string note = " (after " + std::to_string(k) + " scans";
      try {
        if (!odometry.results().empty()) {
          save_partial();
          note += "; their trajectory is in " + partial;
        }
      } catch (const std::exception& also) {
        note += std::string("; saving their trajectory failed: ") + also.what();
      }
      return re::input_error("", e.what() + note + hint + ")");
    };
    for (;;) {
      try {
        if (!src.next(frame)) break;
      } catch (const re::input_error& e) {
        if (!skip_bad_scans) throw failure(e, "; --skip-bad-scans skips unreadable scans");
        ++skipped;
        std::fprintf(stderr, "odometry: skipped: %s\n", e.what());
        continue;
      }
      // Truth in the sensor's own plane (io::sensor_plane_pose: Boreas' radar is z-down), so
      // the planar KITTI figures and the plot are not mirrored.
      gt_pose.reset();
      if (retimed_gt) {
        const auto& p = retimed_gt->at(src.position() - 1);
        gt_pose = re::stamped_pose{p.timestamp_us, re::io::sensor_plane_pose(p.pose).to_se3()};
      } else if (frame.planar_truth) {
        gt_pose = re::stamped_pose{frame.truth->timestamp_us, frame.planar_truth->to_se3()};
      }
      const auto r = [&] {
        try {
          return odometry.process(scan.view());
        } catch (const std::exception& e) {
          throw failure(e, "; the scan: " + src.last_frame());
        }
      }();
      ++k;
      points_extracted += odometry.last_cloud().size();
      points_used += r.points_used;
      if (k % 100 == 0) save_partial();
      if (odo::is_flagged(r.status)) ++flagged;
      if (odo::has(r.status, odo::scan_status::not_converged)) ++capped;
      total_ms += r.times.total_ms;
      extract_ms += r.times.extract_ms;
      assoc_ms += r.times.association_ms;
      solve_ms += r.times.solve_ms;
      search_ms += r.times.search_ms;
      if (gt_pose) {
        gt.push_back(*gt_pose);
        est_with_gt.push_back({r.timestamp_us, r.pose3});
      }
      if (per_scan) {
        double err_t = 0.0, err_r = 0.0, gt_step = 0.0, err_x = 0.0, err_y = 0.0;
        const std::size_t n_gt = gt.size();
        if (gt_pose && n_gt >= 2) {
          const re::se2 g = re::se2::from_se3(gt[n_gt - 2].pose.inverse() * gt[n_gt - 1].pose);
          const re::se2 e =
              re::se2::from_se3(est_with_gt[n_gt - 2].pose.inverse() * est_with_gt[n_gt - 1].pose);
          const re::se2 d = g.inverse() * e;
          err_t = std::hypot(d.x, d.y);
          err_x = d.x;
          err_y = d.y;
          err_r = d.theta;
          gt_step = std::hypot(g.x, g.y);
        }
        std::fprintf(
            stderr,
            "scan %5zu status %2u points %5zu used %5zu matches %5zu it %2d v (%7.3f %7.3f %8.5f) "
            "gt step %6.3f m err %7.4f m (%7.4f %7.4f) %8.4f deg strain %6.2f\n",
            k, static_cast<unsigned>(r.status), odometry.last_cloud().size(), r.points_used,
            r.matches, r.iterations, r.velocity[0], r.velocity[1], r.velocity[2], gt_step, err_t,
            err_x, err_y, err_r * 180.0 / std::numbers::pi, r.yaw_prior_strain);
      }
      if (!quiet && (k % 25 == 0 || k == src.size()))
        std::fprintf(
            stderr,
            "[%5zu/%5zu] %6.1f ms/scan (extract %.1f, assoc %.1f, solve %.1f), %zu flagged\n", k,
            src.size(), total_ms / static_cast<double>(k), extract_ms / static_cast<double>(k),
            assoc_ms / static_cast<double>(k), solve_ms / static_cast<double>(k), flagged);
    }
    const auto& results = odometry.results();
    odo::write_trajectory(out_file.path(), results, fmt_out);
    // The run is complete from here: its trajectory is published whatever happens to the
    // evaluation or the plot, and together with the plot when that is written. Signals are
    // held until then (the evaluation and the plot take well under a second), so a SIGINT or
    // SIGTERM leaves the earlier pair or the new one, never a mix and never a lost run; and
    // OUT.partial goes with the commit of OUT, so a complete OUT never has a checkpoint beside
    // it.
    const re::io::interrupt_cleanup::signals_deferred publishing;
    bool plot_written = false;
    bool published = false;
    const auto publish = [&] {
      if (published) return;
      published = true;
      out_file.commit();
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      fmt::print("wrote {} ({} poses, {})\n", out, results.size(), format);
      if (!plot_written) return;
      plot_file->commit();
      fmt::print("wrote {}\n", plot);
    };
    int rc = 0;
    try {
      if (skipped > 0) fmt::print("skipped {} unreadable scan(s) (--skip-bad-scans)\n", skipped);
      fmt::print(
          "time per scan: {:.1f} ms (extract {:.1f}, association {:.1f}, solve {:.1f}); {} of {} "
          "scans flagged (placed with the motion prior, odometry::is_flagged), {} at the iteration "
          "cap (kept); second-scan overlap search {:.1f} ms once\n",
          total_ms / static_cast<double>(std::max<std::size_t>(k, 1)),
          extract_ms / static_cast<double>(std::max<std::size_t>(k, 1)),
          assoc_ms / static_cast<double>(std::max<std::size_t>(k, 1)),
          solve_ms / static_cast<double>(std::max<std::size_t>(k, 1)), flagged, k, capped,
          search_ms);
      // Two counts: what the extractor returned (as `extract` and compare_extractors count) and
      // what the ICP kept within icp.min_range_m..max_range_m.
      fmt::print(
          "points per scan: {:.1f} extracted (as extract counts), {:.1f} used by the ICP (range "
          "filter)\n",
          static_cast<double>(points_extracted) / static_cast<double>(std::max<std::size_t>(k, 1)),
          static_cast<double>(points_used) / static_cast<double>(std::max<std::size_t>(k, 1)));

      if (gt.size() >= 2) {
        // Frame-to-frame errors (relative motion between consecutive scans).
        double sum_t = 0.0, sum_r = 0.0;
        std::vector<double> signed_heading_rad;  // per pair: estimate - ground truth
        for (std::size_t i = 1; i < gt.size(); ++i) {
          const re::se2 g = re::se2::from_se3(gt[i - 1].pose.inverse() * gt[i].pose);
          const re::se2 e =
              re::se2::from_se3(est_with_gt[i - 1].pose.inverse() * est_with_gt[i].pose);
          const re::se2 d = g.inverse() * e;
          sum_t += std::hypot(d.x, d.y);
          sum_r += std::abs(d.theta);
          signed_heading_rad.push_back(d.theta);
        }
        const double n = static_cast<double>(gt.size() - 1);
        const re::se2 g_end = re::se2::from_se3(gt.front().pose.inverse() * gt.back().pose);
        const re::se2 e_end =
            re::se2::from_se3(est_with_gt.front().pose.inverse() * est_with_gt.back().pose);
        fmt::print(
            "end pose in the first frame: estimate ({:.2f}, {:.2f}, {:.2f} deg), ground truth "
            "({:.2f}, {:.2f}, {:.2f} deg)\n",
            e_end.x, e_end.y, e_end.theta * 180.0 / std::numbers::pi, g_end.x, g_end.y,
            g_end.theta * 180.0 / std::numbers::pi);
        const double end_heading_error_deg =
            std::remainder(e_end.theta - g_end.theta, 2.0 * std::numbers::pi) * 180.0 /
            std::numbers::pi;
        fmt::print("end heading error: {:+.2f} deg\n", end_heading_error_deg);
        // The end heading error is the sum of the per-pair signed heading errors; their scatter
        // says how far it may fall from zero without any bias (docs/odometry.md, "What ten
        // Oxford steps can resolve").
        if (signed_heading_rad.size() >= 3) {
          const auto m = static_cast<double>(signed_heading_rad.size());
          double mean = 0.0;
          for (double v : signed_heading_rad) mean += v;
          mean /= m;
          double var = 0.0;
          for (double v : signed_heading_rad) var += (v - mean) * (v - mean);
          const double sd_deg = std::sqrt(var / (m - 1.0)) * 180.0 / std::numbers::pi;
          const double end_se_deg = std::sqrt(m) * sd_deg;
          fmt::print(
              "heading error per pair: signed mean {:+.4f} deg, standard deviation {:.4f} deg; "
              "end heading standard error sqrt({}) x {:.4f} = {:.2f} deg (end heading error / "
              "standard error = {:+.2f})\n",
              mean * 180.0 / std::numbers::pi, sd_deg, signed_heading_rad.size(), sd_deg,
              end_se_deg, end_se_deg > 0.0 ? end_heading_error_deg / end_se_deg : 0.0);
        }
        // The distance to the nearest reference: the ground truth's, or one given on the command
        // line (docs/odometry.md, "What ten Oxford steps can resolve").
        double nearest_deg = end_heading_error_deg;
        for (double ref_deg : reference_end_headings_deg) {
          const double d = std::remainder(e_end.theta - ref_deg * std::numbers::pi / 180.0,
                                          2.0 * std::numbers::pi) *
                           180.0 / std::numbers::pi;
          fmt::print("end heading against the reference {:.2f} deg: {:+.2f} deg\n", ref_deg, d);
          if (std::abs(d) < std::abs(nearest_deg)) nearest_deg = d;
        }
        if (max_end_heading_error_deg && std::abs(nearest_deg) > *max_end_heading_error_deg) {
          fmt::print("FAILED: end heading error |{:.2f}| deg > {:.2f} deg\n", nearest_deg,
                     *max_end_heading_error_deg);
          rc = 1;
        }
        fmt::print("frame-to-frame error: {:.2f} cm, {:.4f} deg (mean over {} pairs)\n",
                   100.0 * sum_t / n, sum_r / n * 180.0 / std::numbers::pi, gt.size() - 1);
        // KITTI drift, radar-style: first frames every 4 scans (1 s at 4 Hz, as pyboreas 2D).
        re::eval::kitti_options ko;
        ko.step_frames = 4;
        ko.frame_period_s = src.period_s();
        std::vector<re::se2> g2, e2;
        for (std::size_t i = 0; i < gt.size(); ++i) {
          g2.push_back(gt[i].planar());
          e2.push_back(est_with_gt[i].planar());
        }
        const auto kitti =
            re::eval::kitti_errors(std::span<const re::se2>(g2), std::span<const re::se2>(e2), ko);
        if (kitti.empty()) {
          fmt::print("KITTI errors: trajectory shorter than 100 m, no segment\n");
        } else {
          fmt::print("KITTI translational error: {:.3f} %\n", kitti.translation_percent());
          fmt::print("KITTI rotational error: {:.5f} deg/m ({:.3f} deg/100m) over {} segments\n",
                     kitti.rotation_deg_per_m(), 100.0 * kitti.rotation_deg_per_m(),
                     kitti.segments.size());
          if (max_kitti_percent && kitti.translation_percent() > *max_kitti_percent) {
            fmt::print("FAILED: {:.3f} % > {:.3f} %\n", kitti.translation_percent(),
                       *max_kitti_percent);
            rc = 1;
          }
        }
        if (!plot.empty()) {
          re::eval::trajectory_plot(gt, {{extractor, est_with_gt}}, src.name() + " - " + extractor)
              .save(plot_file->path());
          plot_written = true;
        }
      } else {
        const std::string why =
            gt.empty() ? "no ground truth" : "ground truth at one scan only (the errors need two)";
        fmt::print("{}: errors not computed\n", why);
        if (!plot.empty())
          std::fprintf(stderr, "odometry: --plot %s: not written: %s\n", plot.c_str(), why.c_str());
        if (max_kitti_percent || max_end_heading_error_deg) rc = 1;
      }
    } catch (...) {
      publish();  // the trajectory is kept though the evaluation or the plot failed
      throw;
    }
    publish();
    return rc;
  });
}
