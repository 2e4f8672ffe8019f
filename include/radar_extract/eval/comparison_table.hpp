// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/bar_chart.hpp>
#include <radar_extract/eval/summary_statistics.hpp>

namespace radar_extract::eval {

/// @brief One extractor's row of a Table-I-like comparison.
struct comparison_row {
  std::string extractor;              ///< registry name
  std::string parameters;             ///< e.g. "k=5" (shown as given)
  std::vector<double> t_percent;      ///< per sequence, KITTI t_err %; NaN = not evaluated
  std::vector<double> r_milli_deg_m;  ///< per sequence, r_err in 1e-3 deg/m; NaN = not evaluated
  summary runtime_ms;                 ///< extraction time per scan
  summary points;                     ///< points per scan
  std::size_t flagged_scans = 0;      ///< scans the odometry flagged (prior only, diverged, ...)
  /// Optional, one per sequence: each sequence's own runtime, points and flagged scans (the
  /// CSV's per-sequence rows use them; the pooled figures above stay the average row's).
  std::vector<summary> runtime_ms_per_sequence;
  std::vector<summary> points_per_sequence;
  std::vector<std::size_t> flagged_per_sequence;

  /// Mean over the evaluated sequences (pyboreas / the paper: a mean of sequence means).
  [[nodiscard]] double mean_t_percent() const { return mean_finite(t_percent); }
  /// Mean over the evaluated sequences, 1e-3 deg/m.
  [[nodiscard]] double mean_r_milli_deg_m() const { return mean_finite(r_milli_deg_m); }

  [[nodiscard]] static double mean_finite(const std::vector<double>& v) {
    double s = 0;
    std::size_t n = 0;
    for (const double x : v)
      if (std::isfinite(x)) {
        s += x;
        ++n;
      }
    return n ? s / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
  }
};

/// @brief The paper's Table I for one dataset: per extractor ATE(%)/ARE(1e-3 deg/m) on each
/// sequence and on average, extraction runtime and average points, plus an average row.
class comparison_table {
 public:
  /// @param dataset    shown in titles
  /// @param sequences  column names, in the order of the rows' per-sequence vectors
  comparison_table(std::string dataset, std::vector<std::string> sequences)
      : dataset_(std::move(dataset)), sequences_(std::move(sequences)) {}

  /// Adds a row; its per-sequence vectors must have one entry per sequence.
  void add(comparison_row row) {
    if (row.t_percent.size() != sequences_.size() || row.r_milli_deg_m.size() != sequences_.size())
      throw input_error(
          "eval::comparison_table::add(" + row.extractor + ")",
          "needs one t and one r value per sequence (" + std::to_string(sequences_.size()) + ")");
    const auto per_sequence_ok = [&](std::size_t n) { return n == 0 || n == sequences_.size(); };
    if (!per_sequence_ok(row.runtime_ms_per_sequence.size()) ||
        !per_sequence_ok(row.points_per_sequence.size()) ||
        !per_sequence_ok(row.flagged_per_sequence.size()))
      throw input_error("eval::comparison_table::add(" + row.extractor + ")",
                        "per-sequence runtime, points and flagged need one entry per sequence");
    rows_.push_back(std::move(row));
  }

  [[nodiscard]] const std::vector<comparison_row>& rows() const noexcept { return rows_; }
  [[nodiscard]] const std::vector<std::string>& sequences() const noexcept { return sequences_; }

  /// Markdown table; the best (lowest) ATE of each column and the fastest runtime in bold.
  [[nodiscard]] std::string to_markdown() const {
    std::string s = "| Extractor | Parameters | ATE(%)/ARE(1e-3 deg/m) |";
    for (const auto& q : sequences_) s += " " + q + " |";
    s += " Avg runtime (ms) | Avg # points | Flagged scans |\n|---|---|---|";
    for (std::size_t i = 0; i < sequences_.size(); ++i) s += "---|";
    s += "---|---|---|\n";
    const std::size_t best_avg = argmin([](const comparison_row& r) { return r.mean_t_percent(); });
    const std::size_t fastest = argmin([](const comparison_row& r) { return r.runtime_ms.mean; });
    std::vector<std::size_t> best_seq(sequences_.size());
    for (std::size_t q = 0; q < sequences_.size(); ++q)
      best_seq[q] = argmin([q](const comparison_row& r) { return r.t_percent[q]; });
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      const auto& r = rows_[i];
      s += "| " + r.extractor + " | " + r.parameters + " | " +
           bold(i == best_avg, pair(r.mean_t_percent(), r.mean_r_milli_deg_m())) + " |";
      for (std::size_t q = 0; q < sequences_.size(); ++q)
        s += " " + bold(i == best_seq[q], pair(r.t_percent[q], r.r_milli_deg_m[q])) + " |";
      s += " " + bold(i == fastest, num(r.runtime_ms.mean, "%.2f")) + " | " +
           num(r.points.mean, "%.0f") + " | " + std::to_string(r.flagged_scans) + " |\n";
    }
    if (rows_.size() > 1) {
      const comparison_row avg = average_row();
      std::vector<double> mt, mr;
      for (const auto& r : rows_) {
        mt.push_back(r.mean_t_percent());
        mr.push_back(r.mean_r_milli_deg_m());
      }
      // overall: the mean of the extractors' averages (each a mean over its sequences)
      s += "| Average | | " +
           pair(comparison_row::mean_finite(mt), comparison_row::mean_finite(mr)) + " |";
      for (std::size_t q = 0; q < sequences_.size(); ++q)
        s += " " + pair(avg.t_percent[q], avg.r_milli_deg_m[q]) + " |";
      s += " " + num(avg.runtime_ms.mean, "%.2f") + " | " + num(avg.points.mean, "%.0f") + " | |\n";
    }
    return s;
  }

  /// CSV, one line per extractor and sequence plus an `average` line per extractor:
  /// `dataset,extractor,parameters,sequence,t_err_percent,r_err_1e-3deg_per_m,runtime_ms_mean,
  /// runtime_ms_median,runtime_ms_p95,points_mean,flagged_scans`. Per-sequence lines carry the
  /// sequence's own runtime, points and flagged scans when the row has them.
  /// `header = false` leaves out the header line (to append a second dataset's table).
  [[nodiscard]] std::string to_csv(bool header = true) const {
    std::string s = !header ? std::string()
                            : std::string(
                                  "dataset,extractor,parameters,sequence,t_err_percent,r_err_1e-"
                                  "3deg_per_m,runtime_ms_mean,"
                                  "runtime_ms_median,runtime_ms_p95,points_mean,flagged_scans\n");
    for (const auto& r : rows_) {
      const auto tail = [&](const summary& ms, const summary& pts, std::size_t flagged) {
        return "," + num(ms.mean, "%.4f") + "," + num(ms.median, "%.4f") + "," +
               num(ms.p95, "%.4f") + "," + num(pts.mean, "%.2f") + "," + std::to_string(flagged) +
               "\n";
      };
      const std::string head =
          csv_field(dataset_) + "," + csv_field(r.extractor) + "," + csv_field(r.parameters) + ",";
      for (std::size_t q = 0; q < sequences_.size(); ++q) {
        // each sequence's own figures when the row has them, else the pooled ones
        const summary& ms =
            r.runtime_ms_per_sequence.empty() ? r.runtime_ms : r.runtime_ms_per_sequence[q];
        const summary& pts = r.points_per_sequence.empty() ? r.points : r.points_per_sequence[q];
        const std::size_t fl =
            r.flagged_per_sequence.empty() ? r.flagged_scans : r.flagged_per_sequence[q];
        s += head + csv_field(sequences_[q]) + "," + num(r.t_percent[q], "%.6f") + "," +
             num(r.r_milli_deg_m[q], "%.6f") + tail(ms, pts, fl);
      }
      s += head + "average," + num(r.mean_t_percent(), "%.6f") + "," +
           num(r.mean_r_milli_deg_m(), "%.6f") + tail(r.runtime_ms, r.points, r.flagged_scans);
    }
    return s;
  }

  /// Bar chart of the average ATE (%) per extractor, the spread over sequences (population
  /// standard deviation) as error bars.
  [[nodiscard]] bar_chart t_err_chart() const {
    bar_chart c;
    std::vector<std::string> names;
    bar_series s;
    s.label = "ATE (%)";
    for (const auto& r : rows_) {
      names.push_back(r.extractor);
      s.values.push_back(r.mean_t_percent());
      s.errors.push_back(spread(r.t_percent));
    }
    c.title(dataset_ + ": translational drift, mean over sequences (bars: spread)")
        .y_label("t_err [%]")
        .categories(names);
    c.add(std::move(s));
    return c;
  }

  /// Bar chart of the mean extraction runtime (ms/scan).
  [[nodiscard]] bar_chart runtime_chart() const {
    bar_chart c;
    std::vector<std::string> names;
    bar_series s;
    s.label = "ms / scan";
    for (const auto& r : rows_) {
      names.push_back(r.extractor);
      s.values.push_back(r.runtime_ms.mean);
    }
    c.title(dataset_ + ": extraction runtime per scan").y_label("ms").categories(names);
    c.add(std::move(s));
    return c;
  }

  /// The "Average Performance" row: per column, the mean over extractors.
  [[nodiscard]] comparison_row average_row() const {
    comparison_row a;
    a.extractor = "average";
    a.t_percent.assign(sequences_.size(), 0.0);
    a.r_milli_deg_m.assign(sequences_.size(), 0.0);
    for (std::size_t q = 0; q < sequences_.size(); ++q) {
      std::vector<double> t, r;
      for (const auto& row : rows_) {
        t.push_back(row.t_percent[q]);
        r.push_back(row.r_milli_deg_m[q]);
      }
      a.t_percent[q] = comparison_row::mean_finite(t);
      a.r_milli_deg_m[q] = comparison_row::mean_finite(r);
    }
    std::vector<double> rt, pts;
    for (const auto& row : rows_) {
      rt.push_back(row.runtime_ms.mean);
      pts.push_back(row.points.mean);
    }
    a.runtime_ms.mean = comparison_row::mean_finite(rt);
    a.points.mean = comparison_row::mean_finite(pts);
    return a;
  }

 private:
  template <class F>
  [[nodiscard]] std::size_t argmin(F key) const {
    std::size_t best = rows_.size();
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      const double v = key(rows_[i]);
      if (std::isfinite(v) && (best == rows_.size() || v < key(rows_[best]))) best = i;
    }
    return best;
  }
  [[nodiscard]] static double spread(const std::vector<double>& v) {
    std::vector<double> f;
    for (const double x : v)
      if (std::isfinite(x)) f.push_back(x);
    return f.size() > 1 ? summarize(f).stddev : 0.0;
  }
  [[nodiscard]] static std::string num(double v, const char* format) {
    if (!std::isfinite(v)) return "-";
    char buf[48];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
  }
  [[nodiscard]] static std::string pair(double t, double r) {
    return num(t, "%.2f") + "/" + num(r, "%.2f");
  }
  [[nodiscard]] static std::string bold(bool on, const std::string& s) {
    return on && s != "-/-" ? "**" + s + "**" : s;
  }
  [[nodiscard]] static std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }

  std::string dataset_;
  std::vector<std::string> sequences_;
  std::vector<comparison_row> rows_;
};

}  // namespace radar_extract::eval
