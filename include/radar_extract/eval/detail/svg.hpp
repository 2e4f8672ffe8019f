// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <radar_extract/error.hpp>

namespace radar_extract::eval::detail {

/// Escapes text for SVG/XML content and attributes.
[[nodiscard]] inline std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// A coordinate with two decimals (enough for pixels, short files).
[[nodiscard]] inline std::string px(double v) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%.2f", v);
  return buf.data();
}

/// A tick label: shortest of %g with up to 6 significant digits.
[[nodiscard]] inline std::string tick_label(double v) {
  if (std::abs(v) < 1e-12) v = 0.0;
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%.6g", v);
  return buf.data();
}

/// The Matplotlib "tab10" palette: distinct, colour-blind-friendly enough.
[[nodiscard]] inline std::string palette(std::size_t i) {
  static constexpr std::array<const char*, 10> colours{"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                                       "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                                       "#bcbd22", "#17becf"};
  return colours[i % colours.size()];
}

/// Round step (1, 2 or 5 times a power of ten) giving about `target` intervals over `span`.
[[nodiscard]] inline double nice_step(double span, int target = 5) {
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
}

/// Linear ticks covering [lo, hi] at a nice step.
[[nodiscard]] inline std::vector<double> linear_ticks(double lo, double hi, int target = 5) {
  std::vector<double> t;
  const double step = nice_step(hi - lo, target);
  const double eps = 1e-9 * step;
  for (double v = std::ceil((lo - eps) / step) * step; v <= hi + eps; v += step)
    t.push_back(std::abs(v) < eps ? 0.0 : v);
  return t;
}

/// Extends [lo, hi] outward to nice ticks (and away from a zero span).
inline void nice_range(double& lo, double& hi) {
  if (!(hi > lo)) {
    const double pad = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= pad;
    hi += pad;
  }
  const double step = nice_step(hi - lo);
  lo = std::floor(lo / step + 1e-9) * step;
  hi = std::ceil(hi / step - 1e-9) * step;
}

/// Writes text to a file or throws `input_error` naming it.
inline void write_text_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw input_error(file.string(), "cannot open for writing");
  out << text;
  out.flush();  // a full disk shows here, not silently in the destructor
  if (!out) throw input_error(file.string(), "write failed");
}

}  // namespace radar_extract::eval::detail
