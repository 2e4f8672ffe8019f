// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/se2.hpp>

namespace radar_extract::eval {

/// What the study keeps of one scan of one unit.
struct scan_record {
  std::int64_t timestamp_us = 0;
  double extract_ms = 0.0;   ///< extraction time (single thread)
  std::size_t points = 0;    ///< points the extractor gave (the odometry's input)
  bool flagged = false;      ///< the odometry flagged the scan (not ok, not the first)
  se2 estimate;              ///< the odometry's pose at the scan time
  std::optional<se2> truth;  ///< ground truth at the scan time, when known
};

/// @brief The result of one study unit: its key and one record per scan, in scan order.
/// Everything in the report (errors, runtime and point statistics, paths) derives from it.
struct unit_result {
  std::string key;
  std::vector<scan_record> scans;

  /// The text form's first line. v2: the key ends in the code fingerprint (study_unit::key);
  /// v1 files (0.1.x, keyed on the library version only) are stale, never parsed as results.
  static constexpr std::string_view format_line = "radar_extract unit result v2";

  /// Text form: a header line, the key, then one line per scan (doubles in %.17g, so reading
  /// it back gives the same bits).
  [[nodiscard]] std::string to_text() const {
    std::string s = std::string(format_line) + "\nkey " + key + "\nscans " +
                    std::to_string(scans.size()) +
                    "\n# timestamp_us extract_ms points flagged est_x est_y est_theta has_truth "
                    "gt_x gt_y gt_theta\n";
    char buf[512];
    for (const auto& r : scans) {
      const se2 t = r.truth.value_or(se2{});
      std::snprintf(buf, sizeof buf, "%lld %.17g %zu %d %.17g %.17g %.17g %d %.17g %.17g %.17g\n",
                    static_cast<long long>(r.timestamp_us), r.extract_ms, r.points,
                    r.flagged ? 1 : 0, r.estimate.x, r.estimate.y, r.estimate.theta,
                    r.truth ? 1 : 0, t.x, t.y, t.theta);
      s += buf;
    }
    return s + "end\n";
  }

  /// Parses `to_text()`; `where` (a file name) prefixes errors, which name the line.
  [[nodiscard]] static unit_result parse(const std::string& text, const std::string& where) {
    std::istringstream in(text);
    std::string line;
    std::size_t line_no = 0;
    const auto fail = [&](const std::string& what) -> void {
      throw input_error(where + ":" + std::to_string(line_no), what);
    };
    const auto next_line = [&]() -> bool {
      if (!std::getline(in, line)) return false;
      ++line_no;
      return true;
    };
    unit_result r;
    if (!next_line() || line != format_line)
      fail("not a unit result of this format (expected '" + std::string(format_line) + "')");
    if (!next_line() || line.rfind("key ", 0) != 0) fail("expected 'key ...'");
    r.key = line.substr(4);
    if (!next_line() || line.rfind("scans ", 0) != 0) fail("expected 'scans N'");
    const std::size_t count = parse_count(line.substr(6), [&] { fail("bad scan count"); });
    r.scans.reserve(count);
    while (r.scans.size() < count) {
      if (!next_line())
        fail("ends after " + std::to_string(r.scans.size()) + " of " + std::to_string(count) +
             " scans");
      if (!line.empty() && line[0] == '#') continue;
      std::istringstream f(line);
      long long ts = 0;
      std::string ms, est_x, est_y, est_t, gt_x, gt_y, gt_t;
      std::size_t points = 0;
      int flagged = 0, has_truth = 0;
      if (!(f >> ts >> ms >> points >> flagged >> est_x >> est_y >> est_t >> has_truth >> gt_x >>
            gt_y >> gt_t))
        fail("expected 11 fields");
      scan_record s;
      s.timestamp_us = ts;
      s.extract_ms = parse_real(ms, fail);
      s.points = points;
      s.flagged = flagged != 0;
      s.estimate = se2{parse_real(est_x, fail), parse_real(est_y, fail), parse_real(est_t, fail)};
      if (has_truth)
        s.truth = se2{parse_real(gt_x, fail), parse_real(gt_y, fail), parse_real(gt_t, fail)};
      r.scans.push_back(s);
    }
    if (!next_line() || line != "end") fail("missing 'end' (truncated file)");
    return r;
  }

 private:
  template <class Fail>
  [[nodiscard]] static std::size_t parse_count(const std::string& s, Fail fail) {
    std::size_t v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || p != s.data() + s.size()) fail();
    return v;
  }
  template <class Fail>
  [[nodiscard]] static double parse_real(const std::string& s, Fail fail) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);  // accepts nan/inf as written by %.17g
    if (end != s.c_str() + s.size()) fail("bad number '" + s + "'");
    return v;
  }
};

}  // namespace radar_extract::eval
