// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/eval/comparison_table.hpp>

#include "support/data.hpp"

namespace eval = radar_extract::eval;

namespace {
eval::comparison_row row(const std::string& name, std::vector<double> t, std::vector<double> r,
                         double ms, double points) {
  eval::comparison_row x;
  x.extractor = name;
  x.parameters = "k=5";
  x.t_percent = std::move(t);
  x.r_milli_deg_m = std::move(r);
  x.runtime_ms.mean = ms;
  x.points.mean = points;
  return x;
}
}  // namespace

TEST_CASE("comparison_table: Table-I layout, averages and best marks") {
  eval::comparison_table t("sim-F2", {"seq-a", "seq-b"});
  t.add(row("kstrong", {1.0, 1.2}, {3.0, 3.4}, 0.2, 750));
  t.add(row("ca", {1.5, 1.1}, {4.0, 4.4}, 0.9, 1000));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  t.add(row("c19", {nan, 2.0}, {nan, 6.0}, 9.0, 250));
  CHECK(t.rows()[0].mean_t_percent() == doctest::Approx(1.1));
  CHECK(t.rows()[2].mean_t_percent() == doctest::Approx(2.0));  // NaN sequence skipped
  const std::string md = t.to_markdown();
  CHECK(md.find("| kstrong | k=5 | **1.10/3.20** | **1.00/3.00** | 1.20/3.40 | **0.20** | 750 |") !=
        std::string::npos);
  CHECK(md.find("| ca | k=5 | 1.30/4.20 | 1.50/4.00 | **1.10/4.40** |") != std::string::npos);
  CHECK(md.find("| c19 | k=5 | 2.00/6.00 | -/- |") != std::string::npos);
  // average row: per column mean over extractors
  CHECK(md.find("| Average | | 1.47/4.47 | 1.25/3.50 | 1.43/4.60 | 3.37 | 667 | |") !=
        std::string::npos);
  const std::string csv = t.to_csv();
  CHECK(csv.find("sim-F2,kstrong,k=5,seq-a,1.000000,3.000000,0.2000") != std::string::npos);
  CHECK(csv.find("sim-F2,kstrong,k=5,average,1.100000,3.200000") != std::string::npos);
  CHECK(csv.find("sim-F2,c19,k=5,seq-a,-,-") != std::string::npos);
  const std::string chart = t.t_err_chart().to_svg();
  CHECK(chart.find("kstrong") != std::string::npos);
  t.t_err_chart().save(radar_extract::test::output_dir() / "comparison_t_err.svg");
  t.runtime_chart().save(radar_extract::test::output_dir() / "comparison_runtime.svg");
  CHECK_THROWS_AS(t.add(row("bad", {1.0}, {1.0}, 1, 1)), radar_extract::input_error);
}

TEST_CASE("comparison_table: CSV quoting") {
  eval::comparison_table t("d", {"s"});
  auto r = row("cfear", {1.0}, {2.0}, 1, 1);
  r.parameters = "k=20,r=0.5";
  t.add(r);
  CHECK(t.to_csv().find("d,cfear,\"k=20,r=0.5\",s,") != std::string::npos);
}
