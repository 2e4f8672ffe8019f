// SPDX-License-Identifier: BSD-3-Clause
// The study engine's parts: work queue, unit keys, unit results, result store, ranks.
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/eval/coarse_to_fine.hpp>
#include <radar_extract/eval/html_report.hpp>
#include <radar_extract/eval/paper_results.hpp>
#include <radar_extract/eval/progress_bar.hpp>
#include <radar_extract/eval/rank_correlation.hpp>
#include <radar_extract/eval/result_store.hpp>
#include <radar_extract/eval/study_unit.hpp>
#include <radar_extract/eval/unit_result.hpp>
#include <radar_extract/eval/work_queue.hpp>

namespace eval = radar_extract::eval;
namespace fs = std::filesystem;

TEST_CASE("work_queue: every index once, results by index equal for 1, 2 and 7 threads") {
  const auto run = [](std::size_t threads) {
    std::vector<double> out(101, -1.0);
    std::vector<std::atomic<int>> hits(101);
    eval::run_parallel(out.size(), threads, [&](std::size_t i) {
      ++hits[i];
      double s = 0;  // some work that differs per index
      for (std::size_t k = 0; k <= i * 50; ++k) s += std::sin(static_cast<double>(k));
      out[i] = s;
    });
    for (const auto& h : hits) CHECK(h.load() == 1);
    return out;
  };
  const auto one = run(1);
  CHECK(run(2) == one);
  CHECK(run(7) == one);
  CHECK(eval::resolve_thread_count(0) >= 1);
  CHECK(eval::resolve_thread_count(3) == 3);
}

TEST_CASE("work_queue: a throwing task does not stop the others; the lowest index's error wins") {
  std::atomic<int> ran{0};
  try {
    eval::run_parallel(20, 2, [&](std::size_t i) {
      ++ran;
      if (i == 13 || i == 5) throw std::runtime_error("task " + std::to_string(i));
    });
    FAIL("expected an exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) == "task 5");
  }
  CHECK(ran.load() == 20);
  eval::run_parallel(0, 4, [](std::size_t) { FAIL("no task expected"); });
}

TEST_CASE("study_unit: the key has all five parts; the file name is stable and safe") {
  const eval::study_unit u{"ca", "threshold=35,guard=5", "sim-F1-test-0", "v0.1.0;data=ab",
                           "0123456789abcdef"};
  CHECK(u.key() == "ca|threshold=35,guard=5|sim-F1-test-0|v0.1.0;data=ab|code=0123456789abcdef");
  const std::string f = u.file_name();
  CHECK(f.rfind("sim-F1-test-0_ca_", 0) == 0);
  CHECK(f.size() == std::string("sim-F1-test-0_ca_").size() + 16 + 5);
  CHECK(f == u.file_name());
  eval::study_unit v = u;
  v.parameters = "threshold=36,guard=5";
  CHECK(v.file_name() != f);
  v = u;
  v.sequence = "a/b c";
  CHECK(v.file_name().find('/') == std::string::npos);
  // Other code: another key under the same file name (so the new result replaces the stale
  // one), and that name is the one 0.1.x gave the unit (the hash of its key, the identity).
  v = u;
  v.code_version = "fedcba9876543210";
  CHECK(v.key() != u.key());
  CHECK(v.file_name() == f);
  char old_hash[24];
  std::snprintf(old_hash, sizeof old_hash, "%016llx",
                static_cast<unsigned long long>(
                    eval::fnv1a64("ca|threshold=35,guard=5|sim-F1-test-0|v0.1.0;data=ab")));
  CHECK(f == std::string("sim-F1-test-0_ca_") + old_hash + ".unit");
  // FNV-1a reference values (the published test vectors)
  CHECK(eval::fnv1a64("") == 0xcbf29ce484222325ULL);
  CHECK(eval::fnv1a64("a") == 0xaf63dc4c8601ec8cULL);
  CHECK(eval::fnv1a64("foobar") == 0x85944171f73967e8ULL);
}

namespace {
eval::unit_result sample_result(const std::string& key) {
  eval::unit_result r;
  r.key = key;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int k = 0; k < 30; ++k) {
    eval::scan_record s;
    s.timestamp_us = 1640000000000000LL + k * 250000LL;
    s.extract_ms = std::abs(u(rng)) / 7.0;
    s.points = static_cast<std::size_t>(k * 37);
    s.flagged = k % 11 == 3;
    s.estimate = {u(rng), u(rng), u(rng) / 50.0};
    if (k % 5 != 4) s.truth = radar_extract::se2{u(rng), u(rng), u(rng) / 50.0};
    r.scans.push_back(s);
  }
  return r;
}
bool same(const eval::unit_result& a, const eval::unit_result& b) {
  if (a.key != b.key || a.scans.size() != b.scans.size()) return false;
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    const auto &x = a.scans[i], &y = b.scans[i];
    if (x.timestamp_us != y.timestamp_us || x.extract_ms != y.extract_ms || x.points != y.points ||
        x.flagged != y.flagged || x.estimate.x != y.estimate.x || x.estimate.y != y.estimate.y ||
        x.estimate.theta != y.estimate.theta || x.truth.has_value() != y.truth.has_value())
      return false;
    if (x.truth && (x.truth->x != y.truth->x || x.truth->theta != y.truth->theta)) return false;
  }
  return true;
}
}  // namespace

TEST_CASE("unit_result: text round trip keeps every bit; truncated text names the line") {
  const auto r = sample_result("kstrong|k=3|seq|v1");
  const std::string text = r.to_text();
  CHECK(same(eval::unit_result::parse(text, "r.unit"), r));
  const std::string cut = text.substr(0, text.size() / 2);
  CHECK_THROWS_WITH_AS(static_cast<void>(eval::unit_result::parse(cut, "r.unit")),
                       doctest::Contains("r.unit:"), radar_extract::input_error);
  CHECK_THROWS_AS(static_cast<void>(eval::unit_result::parse("hello\n", "x")),
                  radar_extract::input_error);
  std::string no_end = text.substr(0, text.size() - 4);
  CHECK_THROWS_WITH_AS(static_cast<void>(eval::unit_result::parse(no_end, "x")),
                       doctest::Contains("truncated"), radar_extract::input_error);
}

TEST_CASE("result_store: save then load; absent, other key and concurrent saves") {
  const fs::path dir = fs::path(RADAR_EXTRACT_TEST_OUTPUT_DIR) / "result_store";
  fs::remove_all(dir);
  const eval::result_store store(dir);
  const eval::study_unit u{"ca", "threshold=35", "s0", "v1", "c1"};
  CHECK_FALSE(store.load(u).has_value());
  const auto r = sample_result(u.key());
  store.save(u, r);
  const auto back = store.load(u);
  REQUIRE(back.has_value());
  CHECK(same(*back, r));
  // same file name, different key (as after a collision): absent, not a wrong result
  eval::unit_result other = r;
  other.key = "ca|threshold=36|s0|v1|code=c1";
  {
    std::ofstream f(store.path_of(u), std::ios::binary);
    f << other.to_text();
  }
  CHECK_FALSE(store.load(u).has_value());
  CHECK_THROWS_AS(store.save(u, other), radar_extract::input_error);
  // many threads saving different units: each lands complete, no temp file is left
  std::vector<eval::study_unit> units;
  for (int i = 0; i < 24; ++i) units.push_back({"x" + std::to_string(i), "p", "s", "v", "c"});
  eval::run_parallel(units.size(), 4,
                     [&](std::size_t i) { store.save(units[i], sample_result(units[i].key())); });
  for (const auto& v : units) CHECK(store.contains(v));
  for (const auto& e : fs::directory_iterator(dir))
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("rank_correlation: Spearman against the closed form and a tied example") {
  // no ties: rho = 1 - 6 sum d^2 / (n (n^2 - 1))
  const std::vector<double> x{1.87, 1.89, 1.29, 1.84, 1.32, 1.47, 1.62};
  const std::vector<double> y{2.0, 1.5, 0.9, 1.8, 1.1, 1.2, 1.7};
  const auto rx = eval::average_ranks(x), ry = eval::average_ranks(y);
  double d2 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) d2 += (rx[i] - ry[i]) * (rx[i] - ry[i]);
  const double n = static_cast<double>(x.size());
  CHECK(eval::spearman_correlation(x, y) == doctest::Approx(1.0 - 6.0 * d2 / (n * (n * n - 1))));
  CHECK(eval::spearman_correlation(x, x) == doctest::Approx(1.0));
  std::vector<double> asc{1, 2, 3, 4, 5, 6, 7}, desc{7, 6, 5, 4, 3, 2, 1};
  CHECK(eval::spearman_correlation(asc, desc) == doctest::Approx(-1.0));
  // ties: ranks of {1, 2, 2, 3} are {1, 2.5, 2.5, 4}; against {1, 2, 3, 4}:
  // Pearson of the ranks = 4.5 / sqrt(4.5 * 5) = 0.9486833 (scipy.stats.spearmanr gives the same)
  const std::vector<double> t{1, 2, 2, 3}, u{1, 2, 3, 4};
  CHECK(eval::average_ranks(t) == std::vector<double>{1, 2.5, 2.5, 4});
  CHECK(eval::spearman_correlation(t, u) == doctest::Approx(4.5 / std::sqrt(4.5 * 5.0)));
  // non-finite pairs dropped; constant side undefined
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(eval::spearman_correlation(std::vector<double>{1, nan, 3, 2},
                                   std::vector<double>{1, 5, 3, 2}) == doctest::Approx(1.0));
  CHECK(std::isnan(
      eval::spearman_correlation(std::vector<double>{1, 1, 1}, std::vector<double>{1, 2, 3})));
  CHECK_THROWS_AS(static_cast<void>(eval::spearman_correlation(std::vector<double>{1},
                                                               std::vector<double>{1, 2})),
                  radar_extract::input_error);
}

TEST_CASE("paper_results: Table I's average rows are the means of its extractor rows") {
  for (const char* fw : {"F1", "F2"}) {
    const auto rows = eval::paper_table_one(fw);
    REQUIRE(rows.size() == 13);
    double ate = 0, rt = 0, pts = 0;
    for (const auto& r : rows) {
      ate += r.ate_percent;
      rt += r.runtime_ms;
      pts += r.points;
    }
    const auto avg = eval::paper_average(fw);
    REQUIRE(avg.has_value());
    CHECK(ate / 13 == doctest::Approx(avg->ate_percent).epsilon(0.005));
    CHECK(rt / 13 == doctest::Approx(avg->runtime_ms).epsilon(0.002));
    CHECK(pts / 13 == doctest::Approx(avg->points).epsilon(0.002));
    CHECK(eval::paper_testing_dates(fw).size() == 6);
  }
  CHECK(eval::paper_result_of("F2", "kstrong")->ate_percent == 1.03);
  CHECK(eval::paper_table_one("oxford").empty());
}

TEST_CASE("coarse_to_fine: the two-stage search on a known bowl ends at the best point tried") {
  const std::vector<eval::tuning_axis> axes{{"T", {10, 20, 40, 80}, 5, false},
                                            {"k", {1, 4, 8, 16}, 5, true}};
  const auto f = [](const eval::parameter_point& p) {
    return std::pow(std::log(p.at("T") / 33.0), 2) + std::pow(p.at("k") - 6.0, 2) / 10.0;
  };
  const auto coarse = eval::grid_sweep(eval::coarse_axes(axes), f);
  CHECK(coarse.points.size() == 16);
  CHECK(coarse.best_point().at("T") == 40.0);
  CHECK(coarse.best_point().at("k") == 4.0);
  const auto fine_ax = eval::fine_axes(axes, coarse.best_point());
  CHECK(fine_ax[0].values == std::vector<double>{20, 35, 40, 50, 65, 80});
  CHECK(fine_ax[1].values == std::vector<double>{1, 3, 4, 5, 6, 8});  // rounded, best kept
  const auto fine = eval::grid_sweep(fine_ax, f);
  CHECK(fine.best_point().at("T") == 35.0);
  CHECK(fine.best_point().at("k") == 6.0);
  CHECK(fine.best_score() <= coarse.best_score());
  // grid_points: the same order as grid_sweep
  const auto pts = eval::grid_points(fine_ax);
  REQUIRE(pts.size() == fine.points.size());
  for (std::size_t i = 0; i < pts.size(); ++i) CHECK(pts[i].values == fine.points[i].values);
  // edges: the best at an end spans only its one neighbour
  CHECK(eval::fine_values(axes[0], 10.0) == eval::linspace(10, 20, 5));
  CHECK_THROWS_AS(static_cast<void>(eval::fine_values(axes[0], 11.0)), radar_extract::input_error);
  CHECK_THROWS_AS(
      static_cast<void>(eval::coarse_axes(std::vector<eval::tuning_axis>{{"x", {3, 1}, 3, false}})),
      radar_extract::input_error);
}

TEST_CASE("html_report: tables from markdown, images counted, text escaped") {
  eval::html_report h("a <study>");
  h.heading("sim-F2").markdown_table(
      "| Extractor | ATE |\n|---|---|\n| **kstrong** | 0.87/6.34 |\n| ca | 0.68 |\n");
  h.image("t_err.svg", "drift & more");
  const std::string s = h.to_html();
  CHECK(h.table_count() == 1);
  CHECK(h.image_count() == 1);
  CHECK(s.find("<title>a &lt;study&gt;</title>") != std::string::npos);
  CHECK(s.find("<th>Extractor</th><th>ATE</th>") != std::string::npos);
  CHECK(s.find("<td><b>kstrong</b></td><td>0.87/6.34</td>") != std::string::npos);
  CHECK(s.find("<img src=\"t_err.svg\" alt=\"drift &amp; more\">") != std::string::npos);
  CHECK(s.find("---") == std::string::npos);
  CHECK_THROWS_AS(h.markdown_table("no table"), radar_extract::input_error);
}

TEST_CASE("progress_bar: counts from several threads and formats durations") {
  eval::progress_bar bar(1000, "t", nullptr);
  eval::run_parallel(100, 4, [&](std::size_t) { bar.advance(10); });
  CHECK(bar.done() == 1000);
  bar.finish();
  CHECK(eval::format_duration(42.4) == "42 s");
  CHECK(eval::format_duration(185) == "3 min 05 s");
  CHECK(eval::format_duration(3725) == "1 h 02 min");
}

TEST_CASE("progress_bar: no ETA before 1 % is done, then the remaining time at the rate so far") {
  std::FILE* log = std::tmpfile();
  REQUIRE(log != nullptr);
  eval::progress_bar bar(1000, "t", log);
  bar.advance(1);    // 0.1 %: its rate would mostly be start-up time
  bar.advance(199);  // 20 %: the next decile, so a log gets a line
  bar.finish();
  std::rewind(log);
  std::string text;
  for (int c = std::fgetc(log); c != EOF; c = std::fgetc(log)) text.push_back(static_cast<char>(c));
  std::fclose(log);
  const auto first = text.substr(0, text.find('\n'));
  CHECK(first.find("ETA ?") != std::string::npos);
  const auto second = text.substr(text.find('\n') + 1);
  CHECK(second.find("20 %") != std::string::npos);
  CHECK(second.find("ETA ?") == std::string::npos);
}

TEST_CASE("result_store: a unit computed by other code or stored by 0.1.x is stale, not reused") {
  const fs::path dir = fs::path(RADAR_EXTRACT_TEST_OUTPUT_DIR) / "result_store_stale";
  fs::remove_all(dir);
  const eval::result_store store(dir);
  const eval::study_unit built_by_a{"kstrong", "k=3", "s0", "v0.1.1;frames=5", "aaaaaaaaaaaaaaaa"};
  eval::study_unit built_by_b = built_by_a;
  built_by_b.code_version = "bbbbbbbbbbbbbbbb";
  store.save(built_by_a, sample_result(built_by_a.key()));
  CHECK(store.lookup(built_by_a).status == eval::result_store::entry::state::current);

  // The same unit from a build whose fingerprint differs: stale, and the message names both.
  const auto e = store.lookup(built_by_b);
  CHECK(e.status == eval::result_store::entry::state::stale);
  CHECK_FALSE(e.result.has_value());
  CHECK(e.why.find("code=aaaaaaaaaaaaaaaa") != std::string::npos);
  CHECK(e.why.find("code=bbbbbbbbbbbbbbbb") != std::string::npos);
  CHECK(e.why.find(built_by_b.file_name()) != std::string::npos);
  CHECK_FALSE(store.load(built_by_b).has_value());
  // Recomputed, it replaces the stale file: one file, now current for b and stale for a.
  store.save(built_by_b, sample_result(built_by_b.key()));
  CHECK(store.lookup(built_by_b).status == eval::result_store::entry::state::current);
  CHECK(store.lookup(built_by_a).status == eval::result_store::entry::state::stale);
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 1);

  // A file as 0.1.1 wrote it (format v1, key without the code fingerprint) under the same
  // name: stale with a message naming the format; no exception, no reuse.
  {
    std::ofstream f(store.path_of(built_by_b), std::ios::binary | std::ios::trunc);
    f << "radar_extract unit result v1\nkey " << built_by_b.identity()
      << "\nscans 1\n# timestamp_us extract_ms points flagged est_x est_y est_theta has_truth "
         "gt_x gt_y gt_theta\n1 0.5 10 0 0 0 0 0 0 0 0\nend\n";
  }
  const auto old = store.lookup(built_by_b);
  CHECK(old.status == eval::result_store::entry::state::stale);
  CHECK(old.why.find("'radar_extract unit result v1'") != std::string::npos);
  CHECK_FALSE(store.load(built_by_b).has_value());
  CHECK_FALSE(store.contains(built_by_b));
  // The parser itself refuses v1 text (nothing reads it as a current result).
  CHECK_THROWS_AS(static_cast<void>(eval::unit_result::parse(
                      "radar_extract unit result v1\nkey x\nscans 0\nend\n", "old.unit")),
                  radar_extract::input_error);
}
