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

TEST_CASE("comparison_table: per-sequence CSV rows carry each sequence's own runtime and points") {
  eval::comparison_table t("sim-F2", {"s0", "s1"});
  eval::comparison_row r;
  r.extractor = "kstrong";
  r.parameters = "paper-F2";
  r.t_percent = {1.0, 2.0};
  r.r_milli_deg_m = {3.0, 4.0};
  r.runtime_ms_per_sequence = {eval::summarize(std::vector<double>{1.0, 3.0}),
                               eval::summarize(std::vector<double>{10.0})};
  r.points_per_sequence = {eval::summarize(std::vector<double>{1118.0}),
                           eval::summarize(std::vector<double>{1151.0})};
  r.flagged_per_sequence = {0, 2};
  r.runtime_ms = eval::summarize(std::vector<double>{1.0, 3.0, 10.0});
  r.points = eval::summarize(std::vector<double>{1118.0, 1151.0});
  r.flagged_scans = 2;
  t.add(r);
  const std::string csv = t.to_csv();
  CHECK(csv.find("sim-F2,kstrong,paper-F2,s0,1.000000,3.000000,2.0000,2.0000,2.9000,1118.00,0\n") !=
        std::string::npos);
  CHECK(csv.find(
            "sim-F2,kstrong,paper-F2,s1,2.000000,4.000000,10.0000,10.0000,10.0000,1151.00,2\n") !=
        std::string::npos);
  CHECK(csv.find(
            "sim-F2,kstrong,paper-F2,average,1.500000,3.500000,4.6667,3.0000,9.3000,1134.50,2\n") !=
        std::string::npos);
  CHECK(t.to_csv(false).rfind("sim-F2,", 0) == 0);  // no header line
  eval::comparison_row bad = r;
  bad.points_per_sequence.pop_back();
  CHECK_THROWS_AS(t.add(bad), radar_extract::input_error);
}
