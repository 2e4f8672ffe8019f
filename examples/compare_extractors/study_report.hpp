// SPDX-License-Identifier: BSD-3-Clause
// compare_extractors: turns unit results into the report: one Table I per firmware with the
// paper's figures beside ours, report.md / .csv / .json / .html and the pictures.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <radar_extract/eval/bar_chart.hpp>
#include <radar_extract/eval/comparison_table.hpp>
#include <radar_extract/eval/html_report.hpp>
#include <radar_extract/eval/kitti_metrics.hpp>
#include <radar_extract/eval/paper_results.hpp>
#include <radar_extract/eval/pyboreas_metrics.hpp>
#include <radar_extract/eval/rank_correlation.hpp>
#include <radar_extract/eval/summary_statistics.hpp>
#include <radar_extract/eval/svg_plot.hpp>
#include <radar_extract/eval/trajectory_plot.hpp>
#include <radar_extract/eval/unit_result.hpp>
#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/io/cartesian_render.hpp>
#include <radar_extract/io/png_image.hpp>
#include <radar_extract/io/tum_poses.hpp>
#include <radar_extract/stamped_pose.hpp>

#include "study_sources.hpp"

namespace study {

namespace eval = radar_extract::eval;
namespace ex = radar_extract::extractors;
using radar_extract::stamped_pose;
using radar_extract::trajectory;

/// What one unit result gives the report.
struct sequence_figures {
  eval::kitti_result kitti;  ///< pyboreas planar metric (empty: too short or extraction only)
  eval::summary runtime_ms, points;
  std::size_t flagged = 0;
  trajectory estimate, truth;  ///< at the scans with ground truth
  std::vector<double> durations_ms, point_counts;
};

[[nodiscard]] inline sequence_figures figures_of(const eval::unit_result& r, bool odometry) {
  sequence_figures f;
  for (const auto& s : r.scans) {
    f.durations_ms.push_back(s.extract_ms);
    f.point_counts.push_back(static_cast<double>(s.points));
    f.flagged += s.flagged ? 1 : 0;
    if (odometry && s.truth) {
      f.estimate.push_back(stamped_pose{s.timestamp_us, s.estimate.to_se3()});
      f.truth.push_back(stamped_pose{s.timestamp_us, s.truth->to_se3()});
    }
  }
  f.runtime_ms = eval::summarize(f.durations_ms);
  f.points = eval::summarize(f.point_counts);
  if (odometry && f.truth.size() > 1) f.kitti = eval::pyboreas_errors(f.truth, f.estimate);
  return f;
}

/// One table of the report: the testing sequences of one firmware of one dataset.
struct firmware_table {
  std::string name;      ///< e.g. "sim-F2"
  std::string firmware;  ///< "F1", "F2" or ""
  std::vector<const sequence_source*> sequences;
  std::vector<std::string> extractors;
  std::vector<std::string> parameters;                 ///< per extractor, as shown
  std::vector<std::vector<sequence_figures>> figures;  ///< [extractor][sequence]
  bool odometry = true;

  [[nodiscard]] std::vector<std::string> sequence_names() const {
    std::vector<std::string> n;
    for (const auto* s : sequences) n.push_back(s->name());
    return n;
  }
  [[nodiscard]] eval::comparison_table table() const {
    eval::comparison_table t(name, sequence_names());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t e = 0; e < extractors.size(); ++e) {
      eval::comparison_row row;
      row.extractor = extractors[e];
      row.parameters = parameters[e];
      std::vector<double> all_ms, all_points;
      for (const auto& f : figures[e]) {
        row.t_percent.push_back(f.kitti.empty() ? nan : f.kitti.translation_percent());
        row.r_milli_deg_m.push_back(f.kitti.empty() ? nan : 1000.0 * f.kitti.rotation_deg_per_m());
        row.runtime_ms_per_sequence.push_back(f.runtime_ms);
        row.points_per_sequence.push_back(f.points);
        row.flagged_per_sequence.push_back(f.flagged);
        row.flagged_scans += f.flagged;
        all_ms.insert(all_ms.end(), f.durations_ms.begin(), f.durations_ms.end());
        all_points.insert(all_points.end(), f.point_counts.begin(), f.point_counts.end());
      }
      row.runtime_ms = eval::summarize(all_ms);
      row.points = eval::summarize(all_points);
      t.add(std::move(row));
    }
    return t;
  }
  /// Spearman's rank correlation of our average ATE with the paper's over the extractors both
  /// have (NaN without a paper table).
  [[nodiscard]] double spearman_ate(const eval::comparison_table& t) const {
    std::vector<double> ours, paper;
    for (const auto& r : t.rows())
      if (const auto p = eval::paper_result_of(firmware, r.extractor)) {
        ours.push_back(r.mean_t_percent());
        paper.push_back(p->ate_percent);
      }
    return eval::spearman_correlation(ours, paper);
  }
};

[[nodiscard]] inline std::string cell(double v, const char* format) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}
[[nodiscard]] inline std::string ate_are(double t, double r) {
  return cell(t, "%.2f") + "/" + cell(r, "%.2f");
}

/// @brief Table I with the paper beside ours: per extractor our ATE/ARE, the paper's, each
/// testing sequence, runtime and points (ours | paper), flagged scans; the average row; and
/// Spearman's rank correlation of the ATE ranking with the paper's.
[[nodiscard]] inline std::string paper_markdown(const firmware_table& ft,
                                                const eval::comparison_table& t) {
  const bool paper = !eval::paper_table_one(ft.firmware).empty();
  std::string s = "| Extractor | Parameters | ATE(%)/ARE(1e-3 deg/m) |";
  if (paper) s += " Paper |";
  for (const auto& q : t.sequences()) s += " " + q + " |";
  s += " Runtime (ms) |";
  if (paper) s += " Paper |";
  s += " Points |";
  if (paper) s += " Paper |";
  s += " Flagged |\n|---|---|---|";
  const std::size_t cols = t.sequences().size() + 3 + (paper ? 3 : 0);
  for (std::size_t i = 0; i < cols; ++i) s += "---|";
  s += "\n";
  // best ATE (ours) in bold, as the paper does
  std::size_t best = t.rows().size();
  for (std::size_t i = 0; i < t.rows().size(); ++i) {
    const double v = t.rows()[i].mean_t_percent();
    if (std::isfinite(v) && (best == t.rows().size() || v < t.rows()[best].mean_t_percent()))
      best = i;
  }
  for (std::size_t i = 0; i < t.rows().size(); ++i) {
    const auto& r = t.rows()[i];
    const auto p = eval::paper_result_of(ft.firmware, r.extractor);
    const std::string ours = ate_are(r.mean_t_percent(), r.mean_r_milli_deg_m());
    s += "| " + r.extractor + " | " + r.parameters + " | " +
         (i == best && ours != "-/-" ? "**" + ours + "**" : ours) + " |";
    if (paper) s += " " + (p ? ate_are(p->ate_percent, p->are_milli_deg_m) : "-") + " |";
    for (std::size_t q = 0; q < t.sequences().size(); ++q)
      s += " " + ate_are(r.t_percent[q], r.r_milli_deg_m[q]) + " |";
    s += " " + cell(r.runtime_ms.mean, "%.2f") + " |";
    if (paper) s += " " + (p ? cell(p->runtime_ms, "%.2f") : "-") + " |";
    s += " " + cell(r.points.mean, "%.0f") + " |";
    if (paper) s += " " + (p ? cell(p->points, "%.0f") : "-") + " |";
    s += " " + std::to_string(r.flagged_scans) + " |\n";
  }
  const auto avg = t.average_row();
  std::vector<double> mt, mr;
  for (const auto& r : t.rows()) {
    mt.push_back(r.mean_t_percent());
    mr.push_back(r.mean_r_milli_deg_m());
  }
  const auto pa = eval::paper_average(ft.firmware);
  s += "| Average | | " +
       ate_are(eval::comparison_row::mean_finite(mt), eval::comparison_row::mean_finite(mr)) + " |";
  if (paper) s += " " + (pa ? ate_are(pa->ate_percent, pa->are_milli_deg_m) : "-") + " |";
  for (std::size_t q = 0; q < t.sequences().size(); ++q)
    s += " " + ate_are(avg.t_percent[q], avg.r_milli_deg_m[q]) + " |";
  s += " " + cell(avg.runtime_ms.mean, "%.2f") + " |";
  if (paper) s += " " + (pa ? cell(pa->runtime_ms, "%.2f") : "-") + " |";
  s += " " + cell(avg.points.mean, "%.0f") + " |";
  if (paper) s += " " + (pa ? cell(pa->points, "%.0f") : "-") + " |";
  s += " |\n";
  return s;
}

/// The sentence under each table.
[[nodiscard]] inline std::string spearman_line(const firmware_table& ft,
                                               const eval::comparison_table& t) {
  if (eval::paper_table_one(ft.firmware).empty()) return "";
  const double rho = ft.spearman_ate(t);
  return "Spearman rank correlation of the ATE ranking with the paper's Table I (" + ft.firmware +
         ", " + std::to_string(t.rows().size()) +
         " extractors): " + (std::isfinite(rho) ? cell(rho, "%.3f") : std::string("undefined")) +
         "\n";
}

/// Figure 1 of the paper: every extractor's points over the Cartesian image of one scan, one
/// panel per extractor, tiled into one PNG (`panel_px` square panels, up to 4 per row).
inline void save_figure_one(const std::filesystem::path& file, const frame& f,
                            const std::vector<std::string>& extractors,
                            const std::vector<std::string>& presets,
                            const std::vector<ex::parameter_map>& params, int panel_px = 320) {
  namespace io = radar_extract::io;
  io::cartesian_render_options o;
  o.extent_m = 60.0;
  o.metres_per_pixel = 2.0 * o.extent_m / panel_px;
  o.contrast = io::auto_contrast(f.scan.view(), 0.5, 0.999);
  const io::image base = io::render_cartesian(f.scan.view(), o);
  const std::size_t side = base.width, gap = 4;
  const std::size_t per_row = std::min<std::size_t>(4, std::max<std::size_t>(1, extractors.size()));
  const std::size_t rows = (extractors.size() + per_row - 1) / per_row;
  io::image out(per_row * (side + gap), rows * (side + gap), io::pixel_format::rgb8);
  std::fill(out.pixels.begin(), out.pixels.end(), std::uint8_t{255});
  for (std::size_t e = 0; e < extractors.size(); ++e) {
    io::image panel = base;
    radar_extract::point_cloud cloud;
    cloud.scan_timestamp_us = f.scan.timestamp_us();
    ex::registry::builtin()
        .make(extractors[e], presets[e], params[e])
        .extract(f.scan.view(), cloud);
    io::draw_point_cloud(panel, cloud, o, {.colour = io::palette_colour(0), .radius_px = 1});
    const std::size_t ox = (e % per_row) * (side + gap), oy = (e / per_row) * (side + gap);
    for (std::size_t y = 0; y < side; ++y)
      std::copy_n(panel.pixel(0, y), 3 * side, out.pixel(ox, oy + y));
  }
  io::write_png(file, out);
}

}  // namespace study
