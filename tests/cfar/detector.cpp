// SPDX-License-Identifier: BSD-3-Clause
#include <doctest/doctest.h>

#include <radar_extract/cfar/detector.hpp>
#include <radar_extract/cfar/every_bin_grouping.hpp>
#include <radar_extract/cfar/presets.hpp>
#include <radar_extract/cfar/run_max_grouping.hpp>
#include <radar_extract/concepts.hpp>

#include "cfar/reference/compare.hpp"
#include "cfar/reference/paper.hpp"
#include "cfar/reference/scans.hpp"

namespace cfar = radar_extract::cfar;
namespace paper = radar_extract::test::paper;
using radar_extract::point_cloud;
using radar_extract::test::cloud_mismatches;

namespace {

constexpr auto paper_mode = cfar::fidelity::paper;
const cfar::reference_window window{5, 50};

template <class Sample>
void check_paper(paper::kind k, const char* name, const radar_extract::polar_scan_view<Sample>& s) {
  paper::params p;
  point_cloud fast;
  fast.scan_timestamp_us = 0;
  switch (k) {
    case paper::kind::ca:
      p.t = 40;
      cfar::ca_cfar{.threshold = {p.t}, .window = window, .mode = paper_mode}.extract(s, fast);
      break;
    case paper::kind::cago:
      p.t = 30;
      cfar::cago_cfar{.threshold = {p.t}, .window = window, .mode = paper_mode}.extract(s, fast);
      break;
    case paper::kind::caso:
      p.t = 60;
      cfar::caso_cfar{.threshold = {p.t}, .window = window, .mode = paper_mode}.extract(s, fast);
      break;
    case paper::kind::os:
      p.t = 100;
      p.k = 75;
      cfar::os_cfar{
          .estimator = {.k = 75}, .threshold = {p.t}, .window = window, .mode = paper_mode}
          .extract(s, fast);
      break;
    case paper::kind::tm:
      p.t = 100;
      p.n1 = 20;
      p.n2 = 35;
      cfar::tm_cfar{.estimator = {.n1 = 20, .n2 = 35},
                    .threshold = {p.t},
                    .window = window,
                    .mode = paper_mode}
          .extract(s, fast);
      break;
    case paper::kind::msca:
      p.t = 100;
      p.m = 8;
      cfar::msca_cfar{
          .estimator = {.m = 8}, .threshold = {p.t}, .window = window, .mode = paper_mode}
          .extract(s, fast);
      break;
    case paper::kind::is:
      p.t = 30;
      p.alpha = 0.05;
      p.interferers = 6;
      cfar::is_cfar{.estimator = {.alpha = 0.05, .n_ti = 43, .interferers = 6},
                    .threshold = {p.t},
                    .window = window,
                    .mode = paper_mode}
          .extract(s, fast);
      break;
    case paper::kind::vi:
      p.t = 40;
      p.k_vi = 2.5;
      cfar::vi_cfar{.estimator = {.k_vi = 2.5, .k_mr = 1.5},
                    .threshold = {p.t},
                    .window = window,
                    .mode = paper_mode}
          .extract(s, fast);
      break;
    case paper::kind::bfar:
      p.t = 15;
      p.b_db = 40;
      cfar::bfar{.threshold = {15, 40}, .window = window, .mode = paper_mode}.extract(s, fast);
      break;
  }
  const point_cloud plain = paper::run(k, p, s);
  INFO(std::string(name) << ": fast " << fast.size() << ", reference " << plain.size());
  CHECK(plain.size() > 0);
  CHECK(cloud_mismatches(fast, plain) == 0);
}

}  // namespace

TEST_CASE("paper fidelity equals the plain textbook reference") {
#ifdef NDEBUG
  const std::size_t rows = 10;
#else
  const std::size_t rows = 3;  // the textbook reference copies every window: keep it short
#endif
  const auto scan = radar_extract::test::radar_like_scan(rows, 1900, 0.0438, -0.31, 3U);
  const auto fscan = radar_extract::test::to_float(scan);
  const std::pair<paper::kind, const char*> kinds[] = {
      {paper::kind::ca, "ca"}, {paper::kind::cago, "cago"}, {paper::kind::caso, "caso"},
      {paper::kind::os, "os"}, {paper::kind::tm, "tm"},     {paper::kind::msca, "msca"},
      {paper::kind::is, "is"}, {paper::kind::vi, "vi"},     {paper::kind::bfar, "bfar"}};
  for (const auto& [k, name] : kinds) {
    check_paper(k, name, scan.view());
    check_paper(k, name, fscan.view());
  }
}

TEST_CASE("8-bit and float scans give the same points in both fidelities") {
  const auto scan = radar_extract::test::radar_like_scan(8, 1900, 0.0596, 0.0, 5U);
  const auto fscan = radar_extract::test::to_float(scan);
  for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
    auto os = cfar::presets::os(cfar::dataset::f1);
    os.mode = mode;
    auto tm = cfar::presets::tm(cfar::dataset::f1);
    tm.mode = mode;
    CHECK(cloud_mismatches(radar_extract::extract(os, scan.view()),
                           radar_extract::extract(os, fscan.view())) == 0);
    CHECK(cloud_mismatches(radar_extract::extract(tm, scan.view()),
                           radar_extract::extract(tm, fscan.view())) == 0);
  }
}

TEST_CASE("points carry their azimuth's timestamp, angle, index and run-peak intensity") {
  radar_extract::polar_scan<std::uint8_t> scan(3, 400, 0.1, 0.5);
  for (std::size_t a = 0; a < 3; ++a) {
    scan.timestamps_us()[a] = 100 + static_cast<std::int64_t>(a);
    for (std::size_t j = 0; j < 400; ++j) scan.at(a, j) = 40;
  }
  // a 3-bin target on azimuth 1 at bins 200..202, strongest at 201
  scan.at(1, 200) = 120;
  scan.at(1, 201) = 130;
  scan.at(1, 202) = 120;
  const cfar::ca_cfar d{.threshold = {10}, .window = {2, 20}, .gate = {0.0, 100.0}};
  const auto cloud = radar_extract::extract(d, scan.view());
  REQUIRE(cloud.size() == 1);
  CHECK(cloud[0].azimuth_index == 1);
  CHECK(cloud[0].timestamp_us == 101);
  CHECK(cloud[0].azimuth_rad == scan.azimuths_rad()[1]);
  CHECK(cloud[0].range_m == doctest::Approx(201 * 0.1 + 0.5));
  CHECK(cloud[0].intensity == 130.0F);
  // the other groupings on the same scan
  const auto every = radar_extract::extract(
      cfar::detector<cfar::cell_average, cfar::scaled_threshold, cfar::square_law,
                     cfar::every_bin_grouping>{
          .threshold = {10}, .window = {2, 20}, .gate = {0.0, 100.0}},
      scan.view());
  CHECK(every.size() == 3);
  const auto peak = radar_extract::extract(
      cfar::detector<cfar::cell_average, cfar::scaled_threshold, cfar::square_law,
                     cfar::run_max_grouping>{
          .threshold = {10}, .window = {2, 20}, .gate = {0.0, 100.0}},
      scan.view());
  REQUIRE(peak.size() == 1);
  CHECK(peak[0].range_m == doctest::Approx(201 * 0.1 + 0.5));
}

TEST_CASE("bad parameters and scans throw input_error naming the parameter") {
  const auto scan = radar_extract::test::radar_like_scan(2, 600, 0.1, 0.0, 1U);
  CHECK_THROWS_WITH_AS(
      (void)radar_extract::extract(cfar::os_cfar{.estimator = {.k = 100}}, scan.view()),
      doctest::Contains("order_statistic::k"), radar_extract::input_error);
  CHECK_THROWS_WITH_AS(
      (void)radar_extract::extract(cfar::tm_cfar{.estimator = {.n1 = 50, .n2 = 50}}, scan.view()),
      doctest::Contains("trimmed_mean"), radar_extract::input_error);
  CHECK_THROWS_WITH_AS(
      (void)radar_extract::extract(cfar::msca_cfar{.estimator = {.m = 50}}, scan.view()),
      doctest::Contains("minimum_selected::m"), radar_extract::input_error);
  CHECK_THROWS_AS((void)radar_extract::extract(cfar::ca_cfar{.window = {5, 0}}, scan.view()),
                  radar_extract::input_error);
  CHECK_THROWS_AS((void)radar_extract::extract(cfar::ca_cfar{.gate = {10.0, 5.0}}, scan.view()),
                  radar_extract::input_error);
  radar_extract::polar_scan<float> bad(2, 600, 0.1);
  bad.at(1, 300) = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_AS((void)radar_extract::extract(cfar::ca_cfar{}, bad.view()),
                  radar_extract::input_error);
  // rows too short for the window give no points rather than reading outside the row
  radar_extract::polar_scan<std::uint8_t> tiny(2, 50, 0.1);
  CHECK(radar_extract::extract(cfar::ca_cfar{}, tiny.view()).empty());
}

TEST_CASE("a user estimator with only the generic estimate() works and equals CA") {
  struct plain_mean {
    [[nodiscard]] double estimate(const cfar::reference_cells& c) const {
      double s = 0;
      for (double x : c.lag) s += x;
      for (double x : c.lead) s += x;
      return s / static_cast<double>(c.lag.size() + c.lead.size());
    }
  };
  static_assert(cfar::ClutterEstimator<plain_mean> && !cfar::RunningSumEstimator<plain_mean>);
  const auto scan = radar_extract::test::radar_like_scan(6, 1900, 0.0438, 0.0, 9U);
  const auto mine = radar_extract::extract(
      cfar::detector<plain_mean>{.threshold = {40}, .window = window, .mode = paper_mode},
      scan.view());
  const auto ca = radar_extract::extract(
      cfar::ca_cfar{.threshold = {40}, .window = window, .mode = paper_mode}, scan.view());
  CHECK(!ca.empty());
  CHECK(cloud_mismatches(mine, ca) == 0);
}
