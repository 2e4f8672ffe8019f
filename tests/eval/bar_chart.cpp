// SPDX-License-Identifier: BSD-3-Clause
#include <cstddef>
#include <string>

#include <doctest/doctest.h>

#include <radar_extract/eval/bar_chart.hpp>

#include "support/data.hpp"

namespace eval = radar_extract::eval;

namespace {
std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("bar_chart: grouped bars with error bars") {
  eval::bar_chart c;
  c.title("t_err").y_label("%").categories({"kstrong", "ca", "cfear"});
  c.add({.label = "F1", .values = {1.37, 1.87, 1.31}, .errors = {0.1, 0.2, 0.3}, .colour = {}});
  c.add({.label = "F2", .values = {1.03, 1.33, 1.51}, .errors = {}, .colour = "#00ff00"});
  const std::string svg = c.to_svg();
  CHECK(count(svg, "<rect x=") >= 6);
  CHECK(count(svg, "<title>") == 6);
  CHECK(count(svg, "<path d=") == 3);  // error bars of F1 only
  CHECK(svg.find("#00ff00") != std::string::npos);
  CHECK(svg.find("cfear") != std::string::npos);
  CHECK(count(svg, "<text") == count(svg, "</text>"));
  c.save(radar_extract::test::output_dir() / "bar_chart.svg");
  eval::bar_chart bad;
  bad.categories({"a", "b"});
  CHECK_THROWS_AS(bad.add({.label = "x", .values = {1.0}, .errors = {}, .colour = {}}),
                  radar_extract::input_error);
  CHECK_THROWS_AS(bad.add({.label = "x", .values = {1.0, 2.0}, .errors = {1.0}, .colour = {}}),
                  radar_extract::input_error);
}
