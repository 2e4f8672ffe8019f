// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <filesystem>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/affine_threshold.hpp>
#include <radar_extract/cfar/detail/order_prescreen.hpp>
#include <radar_extract/cfar/detector.hpp>
#include <radar_extract/cfar/detector_law.hpp>
#include <radar_extract/cfar/every_bin_grouping.hpp>
#include <radar_extract/cfar/presets.hpp>
#include <radar_extract/cfar/run_max_grouping.hpp>
#include <radar_extract/concepts.hpp>
#include <radar_extract/io/navtech_png.hpp>

#include "cfar/reference/as_coded.hpp"
#include "cfar/reference/compare.hpp"
#include "cfar/reference/paper.hpp"
#include "cfar/reference/scans.hpp"
#include "support/data.hpp"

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
      {
        // the paper presets' reading: the code's half-window sums (~50x the means)
        paper::params q = p;
        q.t = 0.6;
        q.literal = false;
        point_cloud sums;
        cfar::is_cfar{.estimator = {.alpha = 0.05, .n_ti = 43, .interferers = 6, .literal = false},
                      .threshold = {q.t},
                      .window = window,
                      .mode = paper_mode}
            .extract(s, sums);
        const point_cloud plain = paper::run(k, q, s);
        INFO("is (code's sums): fast " << sums.size() << ", reference " << plain.size());
        CHECK(plain.size() > 0);
        CHECK(cloud_mismatches(sums, plain) == 0);
      }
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

namespace {

/// The real Oxford scans (sorted), or none when the data folder is absent.
std::vector<std::filesystem::path> oxford_scans() {
  return radar_extract::test::oxford_scan_files();
}

/// A threshold rule the OS/TM pre-screen does not know (so it takes the exact path for
/// every CUT); it decides like scaled_threshold.
struct plain_rule {
  double scale = 1.0;
  struct bound {
    double scale;
    [[nodiscard]] cfar::cell_state decide(double cut, double z) const noexcept {
      return cut > scale * z ? cfar::cell_state::detected : cfar::cell_state::clear;
    }
  };
  template <class Law>
  [[nodiscard]] bound bind(const Law& /*law*/, cfar::fidelity /*mode*/) const noexcept {
    return {scale};
  }
};

}  // namespace

TEST_CASE("OS and TM (as coded, F1 and F2) equal the plain port on all real Oxford scans") {
  namespace ref = radar_extract::test::as_coded;
  const auto files = oxford_scans();
  if (files.empty()) return;
#ifdef NDEBUG
  const std::size_t use = files.size();  // all of them (11 in oxford_tiny)
  const std::size_t rows = 400;          // F2 (the benchmarked preset); F1 on the first 100
#else
  const std::size_t use = 1;   // sanitizer builds: one scan, 40 azimuths
  const std::size_t rows = 40;
#endif
  for (std::size_t f = 0; f < use; ++f) {
    const auto full = radar_extract::io::read_navtech_png(files[f]);
    for (const auto d : {cfar::dataset::f1, cfar::dataset::f2}) {
      const bool f1 = d == cfar::dataset::f1;
      const auto scan =
          radar_extract::test::first_rows(full, f1 ? std::min<std::size_t>(rows, 100) : rows);
      ref::params os;
      os.threshold = f1 ? 120 : 1000;
      os.kstat = 50;
      ref::params tm;
      tm.threshold = f1 ? 100 : 1050;
      tm.n1 = f1 ? 30 : 44;
      const point_cloud fast_os = radar_extract::extract(cfar::presets::os(d), scan.view());
      const point_cloud fast_tm = radar_extract::extract(cfar::presets::tm(d), scan.view());
      const point_cloud plain_os = ref::run(ref::kind::os, os, scan.view());
      const point_cloud plain_tm = ref::run(ref::kind::tm, tm, scan.view());
      INFO(files[f].filename().string()
           << (f1 ? " F1" : " F2") << ": OS " << fast_os.size() << "/" << plain_os.size() << ", TM "
           << fast_tm.size() << "/" << plain_tm.size());
      CHECK(plain_os.size() > 0);
      CHECK(plain_tm.size() > 0);
      CHECK(cloud_mismatches(fast_os, plain_os) == 0);
      CHECK(cloud_mismatches(fast_tm, plain_tm) == 0);
    }
  }
}

TEST_CASE("OS and TM in paper fidelity equal the textbook reference on real Oxford scans") {
  const auto files = oxford_scans();
  if (files.empty()) return;
#ifdef NDEBUG
  const std::size_t use = std::min<std::size_t>(files.size(), 3);
  const std::size_t rows = 24;
#else
  const std::size_t use = 1;
  const std::size_t rows = 3;  // the textbook reference copies every window
#endif
  for (std::size_t f = 0; f < use; ++f) {
    const auto scan =
        radar_extract::test::first_rows(radar_extract::io::read_navtech_png(files[f]), rows);
    paper::params os;
    os.t = 1000;
    os.k = 51;
    paper::params tm;
    tm.t = 1050;
    tm.n1 = 20;
    tm.n2 = 35;
    const point_cloud fast_os = radar_extract::extract(
        cfar::os_cfar{
            .estimator = {.k = 51}, .threshold = {os.t}, .window = window, .mode = paper_mode},
        scan.view());
    const point_cloud fast_tm =
        radar_extract::extract(cfar::tm_cfar{.estimator = {.n1 = 20, .n2 = 35},
                                             .threshold = {tm.t},
                                             .window = window,
                                             .mode = paper_mode},
                               scan.view());
    const point_cloud plain_os = paper::run(paper::kind::os, os, scan.view());
    const point_cloud plain_tm = paper::run(paper::kind::tm, tm, scan.view());
    INFO(files[f].filename().string() << ": OS " << fast_os.size() << "/" << plain_os.size()
                                      << ", TM " << fast_tm.size() << "/" << plain_tm.size());
    CHECK(plain_os.size() > 0);
    CHECK(plain_tm.size() > 0);
    CHECK(cloud_mismatches(fast_os, plain_os) == 0);
    CHECK(cloud_mismatches(fast_tm, plain_tm) == 0);
  }
}

TEST_CASE("OS and TM as coded equal the plain port on uniform bytes, where ties abound") {
  namespace ref = radar_extract::test::as_coded;
  // T = 100 and 1000 are exactly 20 and 30 byte steps: ties between S and the CUT.
  const auto scan = radar_extract::test::uniform_scan(4, 1900, 0.04381, 23U);
  for (const double t : {100.0, 1000.0, 3.0}) {
    ref::params p;
    p.threshold = t;
    p.n1 = 44;
    const point_cloud os = radar_extract::extract(
        cfar::os_cfar{.estimator = {.k = 50}, .threshold = {t}, .gate = {2.0, 80.0}}, scan.view());
    const point_cloud tm = radar_extract::extract(
        cfar::tm_cfar{.estimator = {.n1 = 44, .n2 = 44}, .threshold = {t}, .gate = {2.0, 80.0}},
        scan.view());
    INFO("T = " << t);
    CHECK(cloud_mismatches(os, ref::run(ref::kind::os, p, scan.view())) == 0);
    CHECK(cloud_mismatches(tm, ref::run(ref::kind::tm, p, scan.view())) == 0);
  }
}

TEST_CASE("OS and TM on 8-bit scans equal the exact float path for many rules") {
  // The float path keeps an exact sorted window and decides every CUT from Z; the 8-bit
  // path decides most CUTs early from the pre-screen. Scales below 1, zero and negative
  // ones, BFAR's affine rule with its skipped cells and a rule the pre-screen does not know
  // exercise every branch of the pre-screen in both fidelities.
  const auto scan = radar_extract::test::radar_like_scan(6, 1900, 0.0438, 0.0, 29U);
  const auto fscan = radar_extract::test::to_float(scan);
  const cfar::range_gate gate{2.0, 80.0};
  std::size_t nonempty = 0;
  for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
    for (const double t : {1000.0, 30.0, 1.0, 0.5, 0.0, -2.0}) {
      const cfar::os_cfar os{
          .estimator = {.k = 60}, .threshold = {t}, .window = window, .gate = gate, .mode = mode};
      const cfar::tm_cfar tm{.estimator = {.n1 = 10, .n2 = 25},
                             .threshold = {t},
                             .window = window,
                             .gate = gate,
                             .mode = mode};
      INFO("T = " << t << (mode == paper_mode ? " paper" : " as coded"));
      const auto a = radar_extract::extract(os, scan.view());
      const auto b = radar_extract::extract(tm, scan.view());
      CHECK(cloud_mismatches(a, radar_extract::extract(os, fscan.view())) == 0);
      CHECK(cloud_mismatches(b, radar_extract::extract(tm, fscan.view())) == 0);
      nonempty += (a.empty() ? 0U : 1U) + (b.empty() ? 0U : 1U);
    }
    const cfar::detector<cfar::order_statistic, cfar::affine_threshold> os_b{
        .estimator = {.k = 50},
        .threshold = {8.0, 30.0},
        .window = window,
        .gate = gate,
        .mode = mode};
    const cfar::detector<cfar::trimmed_mean, cfar::affine_threshold> tm_b{
        .estimator = {.n1 = 30, .n2 = 30},
        .threshold = {8.0, 30.0},
        .window = window,
        .gate = gate,
        .mode = mode};
    const cfar::detector<cfar::trimmed_mean, plain_rule> tm_p{.estimator = {.n1 = 30, .n2 = 30},
                                                              .threshold = {100.0},
                                                              .window = window,
                                                              .gate = gate,
                                                              .mode = mode};
    const cfar::tm_cfar tm_s{.estimator = {.n1 = 30, .n2 = 30},
                             .threshold = {100.0},
                             .window = window,
                             .gate = gate,
                             .mode = mode};
    CHECK(cloud_mismatches(radar_extract::extract(os_b, scan.view()),
                           radar_extract::extract(os_b, fscan.view())) == 0);
    CHECK(cloud_mismatches(radar_extract::extract(tm_b, scan.view()),
                           radar_extract::extract(tm_b, fscan.view())) == 0);
    const auto p8 = radar_extract::extract(tm_p, scan.view());
    CHECK(!p8.empty());
    CHECK(cloud_mismatches(p8, radar_extract::extract(tm_s, scan.view())) == 0);
  }
  CHECK(nonempty > 6);
}

namespace {

/// Rows where TM's screened rank, its end-rank bracket and the bracket's rule decisions meet
/// ties and extremes: all-equal rows (every window one level, so Z is a table value and a
/// CUT 20 levels up is an exact T = 100 tie), alternating extremes, clutter with CUTs at,
/// one level off and far from the tie, a narrow band (many equal ranks), a staircase over
/// the whole byte range, spikes on zeros and dips in 255, and radar-like rows.
radar_extract::polar_scan<std::uint8_t> adversarial_tm_rows() {
  const std::size_t bins = 640;
  const auto noise = radar_extract::test::radar_like_scan(2, bins, 0.0438, 0.0, 31U);
  radar_extract::polar_scan<std::uint8_t> scan(12, bins, 0.0438, 0.0);
  std::mt19937 rng(37U);
  std::uniform_int_distribution<int> band(98, 102);
  for (std::size_t a = 0; a < scan.azimuth_count(); ++a) {
    scan.timestamps_us()[a] = static_cast<std::int64_t>(a);
    for (std::size_t j = 0; j < bins; ++j) {
      int x = 0;
      switch (a) {
        case 0:
          x = 0;
          break;
        case 1:
          x = 128;
          break;
        case 2:
          x = 255;
          break;
        case 3:
          x = j % 2 == 0 ? 0 : 255;
          break;
        case 4:
          x = j % 7 == 0 ? 120 : 100;
          break;
        case 5:
          x = j % 23 < 5 ? 119 + static_cast<int>(j % 3) : 100;
          break;
        case 6:
          x = band(rng) + (j % 31 == 0 ? 20 : 0);
          break;
        case 7:
          x = static_cast<int>(j % 64) * 4;
          break;
        case 8:
          x = j % 13 == 0 ? 255 : 0;
          break;
        case 9:
          x = j % 13 == 0 ? 0 : 255;
          break;
        default:
          x = noise.at(a - 10, j);
          break;
      }
      scan.at(a, j) = static_cast<std::uint8_t>(x);
    }
  }
  return scan;
}

}  // namespace

TEST_CASE("TM with a screened rank above first equals the plain estimator on adversarial rows") {
  // The F1 shape (ranks 30-69) screens a higher rank and brackets the exact path by it; the
  // bracket's ends are decided as the rule's linear form. References: the float path (an
  // exact sorted window, every CUT decided on the plain estimate) and the 8-bit path under a
  // rule the pre-screen does not know (every CUT summed in rank order), both fidelities.
  const auto& v = cfar::square_law::table();
  REQUIRE(cfar::detail::screen_rank(v, 30, 70) > 30);
  const auto scan = adversarial_tm_rows();
  const auto fscan = radar_extract::test::to_float(scan);
  const cfar::range_gate gate{2.0, 80.0};
  std::size_t points = 0;
  for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
    for (const double t : {100.0, 1000.0, 3.0}) {
      const cfar::tm_cfar tm{.estimator = {.n1 = 30, .n2 = 30},
                             .threshold = {t},
                             .window = window,
                             .gate = gate,
                             .mode = mode};
      const cfar::detector<cfar::trimmed_mean, plain_rule> plain{.estimator = {.n1 = 30, .n2 = 30},
                                                                 .threshold = {t},
                                                                 .window = window,
                                                                 .gate = gate,
                                                                 .mode = mode};
      const std::string what =
          (mode == paper_mode ? "paper, T = " : "as coded, T = ") + std::to_string(t);
      INFO(what);
      const auto fast = radar_extract::extract(tm, scan.view());
      CHECK(cloud_mismatches(fast, radar_extract::extract(tm, fscan.view())) == 0);
      CHECK(cloud_mismatches(fast, radar_extract::extract(plain, scan.view())) == 0);
      points += fast.size();
    }
    // BFAR's affine rule: as coded it skips CUTs below its offset (byte 60)
    const cfar::detector<cfar::trimmed_mean, cfar::affine_threshold> affine{
        .estimator = {.n1 = 30, .n2 = 30},
        .threshold = {8.0, 30.0},
        .window = window,
        .gate = gate,
        .mode = mode};
    const auto fast = radar_extract::extract(affine, scan.view());
    CHECK(!fast.empty());
    CHECK(cloud_mismatches(fast, radar_extract::extract(affine, fscan.view())) == 0);
  }
  CHECK(points > 100);
}

namespace {

/// A grouping the detector does not know: it may read any bin's power, so the row's power
/// is always converted for it. Delegates to G.
template <class G>
struct opaque_grouping {
  G inner{};
  template <class Emit>
  void group(std::span<const cfar::cell_state> states, std::size_t first,
             std::span<const double> power, cfar::fidelity mode, Emit&& emit) const {
    inner.group(states, first, power, mode, std::forward<Emit>(emit));
  }
};

// The shipped groupings declare that they read detected bins' power only (OS/TM then skip the
// row's conversion); the wrapper does not, so it gets the whole converted row.
static_assert(cfar::DetectedPowerGrouping<cfar::mean_bin_grouping> &&
              cfar::DetectedPowerGrouping<cfar::run_max_grouping> &&
              cfar::DetectedPowerGrouping<cfar::every_bin_grouping>);
static_assert(!cfar::DetectedPowerGrouping<opaque_grouping<cfar::mean_bin_grouping>>);

/// Same points, in order, with the same range, azimuth and intensity.
std::size_t exact_mismatches(const point_cloud& a, const point_cloud& b) {
  std::size_t bad = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    const auto& p = a[i];
    const auto& q = b[i];
    if (p.azimuth_index != q.azimuth_index || p.range_m != q.range_m || p.intensity != q.intensity)
      ++bad;
  }
  return bad;
}

template <class Estimator, class Grouping>
void check_power_free(const Estimator& e, double t, const cfar::reference_window& w,
                      cfar::fidelity mode, const radar_extract::polar_scan<std::uint8_t>& scan,
                      const radar_extract::polar_scan<std::uint8_t>& other, const char* what) {
  const cfar::detector<Estimator, cfar::scaled_threshold, cfar::square_law, Grouping> known{
      .estimator = e, .threshold = {t}, .window = w, .gate = {2.0, 80.0}, .mode = mode};
  const cfar::detector<Estimator, cfar::scaled_threshold, cfar::square_law,
                       opaque_grouping<Grouping>>
      opaque{.estimator = e, .threshold = {t}, .window = w, .gate = {2.0, 80.0}, .mode = mode};
  const cfar::ca_cfar ca{.threshold = {3.0}, .window = w, .gate = {2.0, 80.0}};
  // the workspace's power rows hold another scan's values before each run (stale power
  // would choose other peaks)
  (void)radar_extract::extract(ca, other.view());
  const point_cloud fast = radar_extract::extract(known, scan.view());
  (void)radar_extract::extract(ca, other.view());
  const point_cloud full = radar_extract::extract(opaque, scan.view());
  INFO(std::string(what) << (mode == paper_mode ? " paper" : " as coded") << ": " << fast.size()
                         << " points");
  CHECK(!fast.empty());
  CHECK(exact_mismatches(fast, full) == 0);
}

}  // namespace

TEST_CASE("OS and TM without the row's power conversion give the same points and intensities") {
  // The ranked path stores the power of the cells it detects; the shipped groupings read
  // no other. A grouping the detector does not know gets the whole converted row.
  const auto files = oxford_scans();
  const auto synthetic = radar_extract::test::radar_like_scan(12, 1900, 0.0438, 0.0, 41U);
  std::vector<radar_extract::polar_scan<std::uint8_t>> scans{synthetic};
  if (!files.empty())
    scans.push_back(
        radar_extract::test::first_rows(radar_extract::io::read_navtech_png(files.front()), 100));
  for (const auto& s : scans) {
    // same shape, other bytes: its CA run leaves other values in the power rows
    const auto other =
        radar_extract::test::radar_like_scan(s.azimuth_count(), s.bin_count(), 0.0438, 0.0, 43U);
    for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
      const cfar::order_statistic os{.k = 50};
      const cfar::trimmed_mean tm{.n1 = 44, .n2 = 30};
      check_power_free<cfar::order_statistic, cfar::mean_bin_grouping>(os, 1000.0, window, mode, s,
                                                                       other, "OS mean bin");
      check_power_free<cfar::order_statistic, cfar::run_max_grouping>(os, 120.0, window, mode, s,
                                                                      other, "OS run max");
      check_power_free<cfar::trimmed_mean, cfar::mean_bin_grouping>(tm, 1050.0, window, mode, s,
                                                                    other, "TM mean bin");
      check_power_free<cfar::trimmed_mean, cfar::run_max_grouping>(tm, 100.0, window, mode, s,
                                                                   other, "TM run max");
      check_power_free<cfar::trimmed_mean, cfar::every_bin_grouping>(tm, 100.0, window, mode, s,
                                                                     other, "TM every bin");
    }
  }
}
