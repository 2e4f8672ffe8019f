// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <cstddef>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/eval/svg_plot.hpp>

#include "support/data.hpp"

namespace eval = radar_extract::eval;

namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

/// The (x, y) pixel pairs of the n-th polyline.
std::vector<std::pair<double, double>> polyline(const std::string& svg, std::size_t n) {
  std::size_t p = 0;
  for (std::size_t i = 0; i <= n; ++i) p = svg.find("<polyline", p + 1);
  const auto a = svg.find("points=\"", p) + 8, b = svg.find('"', a);
  std::istringstream in(svg.substr(a, b - a));
  std::vector<std::pair<double, double>> pts;
  double x = 0, y = 0;
  char comma = 0;
  while (in >> x >> comma >> y) pts.emplace_back(x, y);
  return pts;
}

}  // namespace

TEST_CASE("svg_plot: nice ticks") {
  CHECK(eval::detail::nice_step(10.0) == 2.0);
  CHECK(eval::detail::nice_step(1.0) == doctest::Approx(0.2));
  CHECK(eval::detail::nice_step(700.0) == 100.0);
  const auto t = eval::detail::linear_ticks(-0.3, 1.1);
  REQUIRE(!t.empty());
  CHECK(t.front() >= -0.3);
  CHECK(t.back() <= 1.1 + 1e-12);
  CHECK(std::find(t.begin(), t.end(), 0.0) != t.end());
  double lo = 3.7, hi = 96.0;
  eval::detail::nice_range(lo, hi);
  CHECK(lo == 0.0);
  CHECK(hi == 100.0);
}

TEST_CASE("svg_plot: a line plot has its parts, escaped text and a legend") {
  eval::line_plot p;
  p.title("t_err <vs> length & more").x_label("length [m]").y_label("t_err [%]");
  p.add_line("K-strongest", {100, 200, 300}, {1.0, 1.2, 1.1});
  eval::plot_series s;
  s.label = "CA";
  s.x = {100, 200, 300};
  s.y = {2.0, 1.5, 1.7};
  s.markers = true;
  s.dash = "4 2";
  p.add(s);
  const std::string svg = p.to_svg();
  CHECK(svg.find("<svg") != std::string::npos);
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK(svg.find("t_err &lt;vs&gt; length &amp; more") != std::string::npos);
  CHECK(svg.find("<vs>") == std::string::npos);
  CHECK(svg.find("K-strongest") != std::string::npos);
  CHECK(count(svg, "<polyline") == 2);
  CHECK(count(svg, "<circle") == 3);
  CHECK(svg.find("stroke-dasharray=\"4 2\"") != std::string::npos);
  CHECK(count(svg, "<text") == count(svg, "</text>"));
  CHECK(count(svg, "<g") == count(svg, "</g>"));
  // the two series got different palette colours
  CHECK(p.series()[0].colour != p.series()[1].colour);
  p.save(radar_extract::test::output_dir() / "svg_plot_line.svg");
  std::ifstream back(radar_extract::test::output_dir() / "svg_plot_line.svg");
  std::stringstream ss;
  ss << back.rdbuf();
  CHECK(ss.str() == svg);
}

TEST_CASE("svg_plot: non-finite points break the line; log axes drop non-positive values") {
  eval::line_plot p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.add_line("a", {1, 2, 3, 4, 5}, {1, 2, nan, 4, 5});
  CHECK(count(p.to_svg(), "<polyline") == 2);
  eval::line_plot q;
  q.y_scale(eval::axis_scale::log10).add_line("pfa", {1, 2, 3, 4}, {1e-1, 1e-3, 0.0, 1e-6});
  const std::string svg = q.to_svg();
  CHECK(count(svg, "<polyline") == 2);
  CHECK(svg.find(">1e-6<") != std::string::npos);  // decade labels
  CHECK(svg.find(">0.1<") != std::string::npos);
  CHECK(svg.find("nan") == std::string::npos);
  q.save(radar_extract::test::output_dir() / "svg_plot_log.svg");
  eval::line_plot bad;
  CHECK_THROWS_AS(bad.add_line("x", {1, 2}, {1}), radar_extract::input_error);
  eval::line_plot bad_range;
  bad_range.y_scale(eval::axis_scale::log10).y_range(0.0, 1.0).add_line("x", {1}, {1});
  CHECK_THROWS_AS((void)bad_range.to_svg(), radar_extract::input_error);
}

TEST_CASE("svg_plot: equal aspect gives the same pixels per metre on both axes") {
  eval::line_plot p;
  p.equal_aspect().size(800, 400).add_line("path", {0, 100, 100, 0, 0}, {0, 0, 10, 10, 0});
  const auto pts = polyline(p.to_svg(), 0);
  REQUIRE(pts.size() == 5);
  const double sx = std::abs(pts[1].first - pts[0].first) / 100.0;
  const double sy = std::abs(pts[2].second - pts[1].second) / 10.0;
  CHECK(sx == doctest::Approx(sy).epsilon(1e-3));
  // without equal aspect the 10 m side fills the height
  eval::line_plot q;
  q.size(800, 400).add_line("path", {0, 100, 100, 0, 0}, {0, 0, 10, 10, 0});
  const auto qp = polyline(q.to_svg(), 0);
  CHECK(std::abs(qp[2].second - qp[1].second) / 10.0 > 2.0 * sx);
}
