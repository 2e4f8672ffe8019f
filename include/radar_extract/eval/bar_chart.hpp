// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/detail/svg.hpp>

namespace radar_extract::eval {

/// @brief One series of a `bar_chart`: a value per category, optional symmetric error bars.
struct bar_series {
  std::string label;           ///< legend text; empty = no legend entry
  std::vector<double> values;  ///< one per category; non-finite = no bar
  std::vector<double> errors;  ///< empty, or one half-width per category
  std::string colour;          ///< empty = the next palette colour
};

/// @brief A grouped bar chart in SVG (categories along x, one bar per series in each group),
/// with optional error bars. For example t_err per extractor, one series per dataset.
class bar_chart {
 public:
  bar_chart& title(std::string t) {
    title_ = std::move(t);
    return *this;
  }
  bar_chart& y_label(std::string l) {
    y_label_ = std::move(l);
    return *this;
  }
  bar_chart& categories(std::vector<std::string> c) {
    categories_ = std::move(c);
    return *this;
  }
  bar_chart& size(int width, int height) {
    width_ = width;
    height_ = height;
    return *this;
  }
  /// Adds a series; its sizes must match the categories (set those first).
  bar_chart& add(bar_series s) {
    if (s.values.size() != categories_.size())
      throw input_error("eval::bar_chart::add(" + s.label + ")",
                        std::to_string(s.values.size()) + " values for " +
                            std::to_string(categories_.size()) + " categories");
    if (!s.errors.empty() && s.errors.size() != s.values.size())
      throw input_error("eval::bar_chart::add(" + s.label + ")",
                        "errors must be empty or one per value");
    if (s.colour.empty()) s.colour = detail::palette(series_.size());
    series_.push_back(std::move(s));
    return *this;
  }

  /// The SVG document.
  [[nodiscard]] std::string to_svg() const {
    using detail::px;
    const bool slanted = categories_.size() > 6;
    const double left = 72, right = 16, top = title_.empty() ? 16 : 36;
    const double bottom = slanted ? 80 : 44;
    const double w = std::max(10.0, width_ - left - right);
    const double h = std::max(10.0, height_ - top - bottom);
    double lo = 0.0, hi = 0.0;
    for (const auto& s : series_)
      for (std::size_t i = 0; i < s.values.size(); ++i) {
        if (!std::isfinite(s.values[i])) continue;
        const double e =
            s.errors.empty() || !std::isfinite(s.errors[i]) ? 0.0 : std::abs(s.errors[i]);
        lo = std::min(lo, s.values[i] - e);
        hi = std::max(hi, s.values[i] + e);
      }
    detail::nice_range(lo, hi);
    const auto fy = [&](double v) { return top + (1.0 - (v - lo) / (hi - lo)) * h; };
    std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width_) +
         "\" height=\"" + std::to_string(height_) + "\" viewBox=\"0 0 " + std::to_string(width_) +
         " " + std::to_string(height_) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    if (!title_.empty())
      s += "<text x=\"" + px(left + w / 2) +
           "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" + detail::xml_escape(title_) +
           "</text>\n";
    s += "<g class=\"y-ticks\" stroke=\"#dddddd\">\n";
    for (const double t : detail::linear_ticks(lo, hi)) {
      s += "<line x1=\"" + px(left) + "\" y1=\"" + px(fy(t)) + "\" x2=\"" + px(left + w) +
           "\" y2=\"" + px(fy(t)) + "\"/><text x=\"" + px(left - 6) + "\" y=\"" + px(fy(t) + 4) +
           "\" text-anchor=\"end\" stroke=\"none\" fill=\"black\">" + detail::tick_label(t) +
           "</text>\n";
    }
    s += "</g>\n";
    if (!y_label_.empty())
      s += "<text transform=\"translate(16," + px(top + h / 2) +
           ") rotate(-90)\" text-anchor=\"middle\">" + detail::xml_escape(y_label_) + "</text>\n";
    const double n_cat = static_cast<double>(std::max<std::size_t>(1, categories_.size()));
    const double group = w / n_cat;
    const double n_ser = static_cast<double>(std::max<std::size_t>(1, series_.size()));
    const double bar = 0.8 * group / n_ser;
    for (std::size_t c = 0; c < categories_.size(); ++c) {
      const double gx = left + group * static_cast<double>(c);
      for (std::size_t k = 0; k < series_.size(); ++k) {
        const auto& ser = series_[k];
        const double v = ser.values[c];
        if (!std::isfinite(v)) continue;
        const double x = gx + 0.1 * group + bar * static_cast<double>(k);
        const double y0 = fy(std::max(0.0, std::min(v, hi))),
                     y1 = fy(std::min(0.0, std::max(v, lo)));
        s += "<rect x=\"" + px(x) + "\" y=\"" + px(std::min(y0, y1)) + "\" width=\"" +
             px(bar * 0.92) + "\" height=\"" + px(std::abs(y1 - y0)) + "\" fill=\"" +
             detail::xml_escape(ser.colour) + "\"><title>" + detail::xml_escape(ser.label) + " " +
             detail::xml_escape(categories_[c]) + ": " + detail::tick_label(v) +
             "</title></rect>\n";
        if (!ser.errors.empty() && std::isfinite(ser.errors[c]) && ser.errors[c] != 0.0) {
          const double e = std::abs(ser.errors[c]), cx = x + 0.46 * bar;
          s += "<path d=\"M" + px(cx) + " " + px(fy(v - e)) + "V" + px(fy(v + e)) + "M" +
               px(cx - 3) + " " + px(fy(v - e)) + "h6M" + px(cx - 3) + " " + px(fy(v + e)) +
               "h6\" stroke=\"black\" fill=\"none\"/>\n";
        }
      }
      const double lx = gx + group / 2, ly = top + h + 16;
      if (slanted)
        s += "<text transform=\"translate(" + px(lx) + "," + px(ly) +
             ") rotate(-35)\" text-anchor=\"end\">" + detail::xml_escape(categories_[c]) +
             "</text>\n";
      else
        s += "<text x=\"" + px(lx) + "\" y=\"" + px(ly) + "\" text-anchor=\"middle\">" +
             detail::xml_escape(categories_[c]) + "</text>\n";
    }
    s += "<line x1=\"" + px(left) + "\" y1=\"" + px(fy(0.0)) + "\" x2=\"" + px(left + w) +
         "\" y2=\"" + px(fy(0.0)) + "\" stroke=\"black\"/>\n";
    s += "<rect x=\"" + px(left) + "\" y=\"" + px(top) + "\" width=\"" + px(w) + "\" height=\"" +
         px(h) + "\" fill=\"none\" stroke=\"black\"/>\n";
    // legend, top right
    std::size_t shown = 0, longest = 0;
    for (const auto& ser : series_)
      if (!ser.label.empty()) {
        ++shown;
        longest = std::max(longest, ser.label.size());
      }
    if (shown > 0) {
      const double bw = 30.0 + 7.0 * static_cast<double>(longest);
      const double x0 = left + w - bw - 8, y0 = top + 8;
      s += "<g class=\"legend\"><rect x=\"" + px(x0) + "\" y=\"" + px(y0) + "\" width=\"" + px(bw) +
           "\" height=\"" + px(8.0 + 16.0 * static_cast<double>(shown)) +
           "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999999\"/>\n";
      std::size_t i = 0;
      for (const auto& ser : series_) {
        if (ser.label.empty()) continue;
        const double y = y0 + 4 + 16.0 * (static_cast<double>(i++) + 0.5);
        s += "<rect x=\"" + px(x0 + 6) + "\" y=\"" + px(y - 5) +
             "\" width=\"14\" height=\"10\" fill=\"" + detail::xml_escape(ser.colour) +
             "\"/><text x=\"" + px(x0 + 26) + "\" y=\"" + px(y + 4) + "\">" +
             detail::xml_escape(ser.label) + "</text>\n";
      }
      s += "</g>\n";
    }
    return s + "</svg>\n";
  }

  /// Writes `to_svg()` to `file`.
  void save(const std::filesystem::path& file) const { detail::write_text_file(file, to_svg()); }

 private:
  std::string title_, y_label_;
  std::vector<std::string> categories_;
  std::vector<bar_series> series_;
  int width_ = 720, height_ = 420;
};

}  // namespace radar_extract::eval
