// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/detail/svg.hpp>

namespace radar_extract::eval {

/// Scale of a plot axis.
enum class axis_scale { linear, log10 };

/// Where the legend goes (inside the plot area).
enum class legend_position { top_right, top_left, bottom_right, bottom_left, none };

/// @brief One curve of a `line_plot`: x and y of equal length. Non-finite points (and
/// non-positive ones on a log axis) break the line instead of being drawn.
struct plot_series {
  std::string label;  ///< legend text; empty = not in the legend
  std::vector<double> x, y;
  std::string colour;    ///< any SVG colour; empty = the next palette colour
  bool line = true;      ///< connect the points
  bool markers = false;  ///< draw a circle at each point
  double width = 1.5;    ///< line width, px
  std::string dash;      ///< SVG stroke-dasharray, e.g. "6 3"; empty = solid
};

/// @brief A dependency-free SVG line plot: axes with ticks and labels, linear or log10 axes,
/// a legend, an optional equal aspect (for trajectories).
///
/// @code
/// eval::line_plot p;
/// p.title("Pfa").x_label("T").y_label("Pfa").y_scale(eval::axis_scale::log10);
/// p.add({.label = "CA", .x = t, .y = pfa});
/// p.save("pfa.svg");
/// @endcode
class line_plot {
 public:
  line_plot& title(std::string t) {
    title_ = std::move(t);
    return *this;
  }
  line_plot& x_label(std::string l) {
    x_label_ = std::move(l);
    return *this;
  }
  line_plot& y_label(std::string l) {
    y_label_ = std::move(l);
    return *this;
  }
  line_plot& x_scale(axis_scale s) {
    x_scale_ = s;
    return *this;
  }
  line_plot& y_scale(axis_scale s) {
    y_scale_ = s;
    return *this;
  }
  /// Fixes the x range (otherwise the data's, widened to round ticks).
  line_plot& x_range(double lo, double hi) {
    x_range_ = {lo, hi};
    return *this;
  }
  /// Fixes the y range.
  line_plot& y_range(double lo, double hi) {
    y_range_ = {lo, hi};
    return *this;
  }
  /// Same metres per pixel on both axes (linear axes only): for trajectories.
  line_plot& equal_aspect(bool on = true) {
    equal_aspect_ = on;
    return *this;
  }
  /// Canvas size in pixels.
  line_plot& size(int width, int height) {
    width_ = width;
    height_ = height;
    return *this;
  }
  line_plot& legend(legend_position p) {
    legend_ = p;
    return *this;
  }
  /// Adds a curve; throws `input_error` if x and y differ in length.
  line_plot& add(plot_series s) {
    if (s.x.size() != s.y.size())
      throw input_error("eval::line_plot::add(" + s.label + ")",
                        "x has " + std::to_string(s.x.size()) + " values but y has " +
                            std::to_string(s.y.size()));
    if (s.colour.empty()) s.colour = detail::palette(series_.size());
    series_.push_back(std::move(s));
    return *this;
  }
  /// Adds a plain line.
  line_plot& add_line(std::string label, std::vector<double> x, std::vector<double> y) {
    plot_series s;
    s.label = std::move(label);
    s.x = std::move(x);
    s.y = std::move(y);
    return add(std::move(s));
  }
  /// The curves added so far.
  [[nodiscard]] const std::vector<plot_series>& series() const noexcept { return series_; }

  /// The SVG document.
  [[nodiscard]] std::string to_svg() const {
    const double left = 72, right = 16, top = title_.empty() ? 16 : 36, bottom = 52;
    const double w = std::max(10.0, width_ - left - right);
    const double h = std::max(10.0, height_ - top - bottom);
    // plain variables, not structured bindings: clang 14 cannot capture those in lambdas
    const auto xr = range_of(true), yr = range_of(false);
    double xlo = xr.first, xhi = xr.second, ylo = yr.first, yhi = yr.second;
    if (equal_aspect_ && x_scale_ == axis_scale::linear && y_scale_ == axis_scale::linear) {
      const double upp = std::max((xhi - xlo) / w, (yhi - ylo) / h);
      const double cx = 0.5 * (xlo + xhi), cy = 0.5 * (ylo + yhi);
      xlo = cx - 0.5 * upp * w;
      xhi = cx + 0.5 * upp * w;
      ylo = cy - 0.5 * upp * h;
      yhi = cy + 0.5 * upp * h;
    }
    const auto fx = [&](double v) {
      const double t = x_scale_ == axis_scale::log10
                           ? (std::log10(v) - std::log10(xlo)) / (std::log10(xhi) - std::log10(xlo))
                           : (v - xlo) / (xhi - xlo);
      return left + t * w;
    };
    const auto fy = [&](double v) {
      const double t = y_scale_ == axis_scale::log10
                           ? (std::log10(v) - std::log10(ylo)) / (std::log10(yhi) - std::log10(ylo))
                           : (v - ylo) / (yhi - ylo);
      return top + (1.0 - t) * h;
    };
    using detail::px;
    std::string s;
    s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width_) +
         "\" height=\"" + std::to_string(height_) + "\" viewBox=\"0 0 " + std::to_string(width_) +
         " " + std::to_string(height_) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    s += "<defs><clipPath id=\"plot-area\"><rect x=\"" + px(left) + "\" y=\"" + px(top) +
         "\" width=\"" + px(w) + "\" height=\"" + px(h) + "\"/></clipPath></defs>\n";
    if (!title_.empty())
      s += "<text x=\"" + px(left + w / 2) +
           "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" + detail::xml_escape(title_) +
           "</text>\n";
    // grid, ticks and tick labels
    s += "<g class=\"x-ticks\" stroke=\"#dddddd\">\n";
    for (const double t : ticks(xlo, xhi, x_scale_)) {
      const double X = fx(t);
      s += "<line x1=\"" + px(X) + "\" y1=\"" + px(top) + "\" x2=\"" + px(X) + "\" y2=\"" +
           px(top + h) + "\"/>";
      s += "<text x=\"" + px(X) + "\" y=\"" + px(top + h + 16) +
           "\" text-anchor=\"middle\" stroke=\"none\" fill=\"black\">" + label_of(t, x_scale_) +
           "</text>\n";
    }
    s += "</g>\n<g class=\"y-ticks\" stroke=\"#dddddd\">\n";
    for (const double t : ticks(ylo, yhi, y_scale_)) {
      const double Y = fy(t);
      s += "<line x1=\"" + px(left) + "\" y1=\"" + px(Y) + "\" x2=\"" + px(left + w) + "\" y2=\"" +
           px(Y) + "\"/>";
      s += "<text x=\"" + px(left - 6) + "\" y=\"" + px(Y + 4) +
           "\" text-anchor=\"end\" stroke=\"none\" fill=\"black\">" + label_of(t, y_scale_) +
           "</text>\n";
    }
    s += "</g>\n";
    s += "<rect x=\"" + px(left) + "\" y=\"" + px(top) + "\" width=\"" + px(w) + "\" height=\"" +
         px(h) + "\" fill=\"none\" stroke=\"black\"/>\n";
    if (!x_label_.empty())
      s += "<text x=\"" + px(left + w / 2) + "\" y=\"" + px(top + h + 38) +
           "\" text-anchor=\"middle\">" + detail::xml_escape(x_label_) + "</text>\n";
    if (!y_label_.empty())
      s += "<text transform=\"translate(16," + px(top + h / 2) +
           ") rotate(-90)\" text-anchor=\"middle\">" + detail::xml_escape(y_label_) + "</text>\n";
    // curves
    s += "<g clip-path=\"url(#plot-area)\">\n";
    for (const auto& c : series_) {
      const std::string stroke = " stroke=\"" + detail::xml_escape(c.colour) + "\"";
      if (c.line) {
        std::string pts;
        const auto flush = [&] {
          if (!pts.empty())
            s += "<polyline fill=\"none\"" + stroke + " stroke-width=\"" + px(c.width) + "\"" +
                 (c.dash.empty() ? std::string() : " stroke-dasharray=\"" + c.dash + "\"") +
                 " stroke-linejoin=\"round\" points=\"" + pts + "\"/>\n";
          pts.clear();
        };
        for (std::size_t i = 0; i < c.x.size(); ++i) {
          if (!drawable(c.x[i], c.y[i])) {
            flush();
            continue;
          }
          pts += px(fx(c.x[i])) + "," + px(fy(c.y[i])) + " ";
        }
        flush();
      }
      if (c.markers) {
        s += "<g fill=\"" + detail::xml_escape(c.colour) + "\">";
        for (std::size_t i = 0; i < c.x.size(); ++i)
          if (drawable(c.x[i], c.y[i]))
            s += "<circle cx=\"" + px(fx(c.x[i])) + "\" cy=\"" + px(fy(c.y[i])) + "\" r=\"2.5\"/>";
        s += "</g>\n";
      }
    }
    s += "</g>\n";
    s += legend_svg(left, top, w, h);
    s += "</svg>\n";
    return s;
  }

  /// Writes `to_svg()` to `file` (throws `input_error` naming the file on failure).
  void save(const std::filesystem::path& file) const { detail::write_text_file(file, to_svg()); }

 private:
  [[nodiscard]] bool drawable(double x, double y) const noexcept {
    return std::isfinite(x) && std::isfinite(y) && (x_scale_ != axis_scale::log10 || x > 0.0) &&
           (y_scale_ != axis_scale::log10 || y > 0.0);
  }

  [[nodiscard]] std::pair<double, double> range_of(bool is_x) const {
    const auto& fixed = is_x ? x_range_ : y_range_;
    const axis_scale scale = is_x ? x_scale_ : y_scale_;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& c : series_)
      for (std::size_t i = 0; i < c.x.size(); ++i)
        if (drawable(c.x[i], c.y[i])) {
          const double v = is_x ? c.x[i] : c.y[i];
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
    if (fixed) {
      lo = fixed->first;
      hi = fixed->second;
      if (scale == axis_scale::log10 && !(lo > 0.0))
        throw input_error("eval::line_plot", "a log axis range must be positive");
      if (hi > lo) return {lo, hi};
    }
    if (!std::isfinite(lo)) {  // no data: a unit range
      lo = scale == axis_scale::log10 ? 1.0 : 0.0;
      hi = scale == axis_scale::log10 ? 10.0 : 1.0;
    }
    if (scale == axis_scale::log10) {
      lo = std::pow(10.0, std::floor(std::log10(lo)));
      hi = std::pow(10.0, std::ceil(std::log10(hi)));
      if (!(hi > lo)) hi = lo * 10.0;
      return {lo, hi};
    }
    detail::nice_range(lo, hi);
    return {lo, hi};
  }

  [[nodiscard]] static std::vector<double> ticks(double lo, double hi, axis_scale scale) {
    if (scale == axis_scale::linear) return detail::linear_ticks(lo, hi);
    std::vector<double> t;
    const int d0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
    const int d1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
    const int every = std::max(1, (d1 - d0 + 7) / 8);  // at most ~8 labelled decades
    for (int d = d0; d <= d1; d += every) t.push_back(std::pow(10.0, d));
    return t;
  }

  [[nodiscard]] static std::string label_of(double v, axis_scale scale) {
    if (scale == axis_scale::log10) {
      const int d = static_cast<int>(std::lround(std::log10(v)));
      if (d >= -2 && d <= 3) return detail::tick_label(v);
      return "1e" + std::to_string(d);
    }
    return detail::tick_label(v);
  }

  [[nodiscard]] std::string legend_svg(double left, double top, double w, double h) const {
    std::vector<const plot_series*> shown;
    for (const auto& c : series_)
      if (!c.label.empty()) shown.push_back(&c);
    if (shown.empty() || legend_ == legend_position::none) return {};
    std::size_t longest = 0;
    for (const auto* c : shown) longest = std::max(longest, c->label.size());
    const double bw = 34.0 + 7.0 * static_cast<double>(longest), row = 16.0;
    const double bh = 8.0 + row * static_cast<double>(shown.size());
    const bool right_side =
        legend_ == legend_position::top_right || legend_ == legend_position::bottom_right;
    const bool top_side =
        legend_ == legend_position::top_right || legend_ == legend_position::top_left;
    const double x0 = right_side ? left + w - bw - 8 : left + 8;
    const double y0 = top_side ? top + 8 : top + h - bh - 8;
    using detail::px;
    std::string s = "<g class=\"legend\">\n<rect x=\"" + px(x0) + "\" y=\"" + px(y0) +
                    "\" width=\"" + px(bw) + "\" height=\"" + px(bh) +
                    "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999999\"/>\n";
    for (std::size_t i = 0; i < shown.size(); ++i) {
      const double y = y0 + 4 + row * (static_cast<double>(i) + 0.5);
      const auto& c = *shown[i];
      s += "<line x1=\"" + px(x0 + 6) + "\" y1=\"" + px(y) + "\" x2=\"" + px(x0 + 26) + "\" y2=\"" +
           px(y) + "\" stroke=\"" + detail::xml_escape(c.colour) + "\" stroke-width=\"" +
           px(std::max(c.width, 2.0)) + "\"" +
           (c.dash.empty() ? std::string() : " stroke-dasharray=\"" + c.dash + "\"") + "/>";
      s += "<text x=\"" + px(x0 + 30) + "\" y=\"" + px(y + 4) + "\">" +
           detail::xml_escape(c.label) + "</text>\n";
    }
    return s + "</g>\n";
  }

  std::string title_, x_label_, y_label_;
  axis_scale x_scale_ = axis_scale::linear, y_scale_ = axis_scale::linear;
  std::optional<std::pair<double, double>> x_range_, y_range_;
  bool equal_aspect_ = false;
  int width_ = 640, height_ = 420;
  legend_position legend_ = legend_position::top_right;
  std::vector<plot_series> series_;
};

}  // namespace radar_extract::eval
