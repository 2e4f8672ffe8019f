// SPDX-License-Identifier: BSD-3-Clause
// A user's own threshold rule S = T*Z + b (examples/custom_cfar/margin_threshold.hpp), opted
// into the linear fast paths by its `linear()` alone, decides exactly as the per-cell
// definition (the estimator's `estimate` per CUT, the rule's `decide`) on real Oxford scans
// and random rows, for every shipped estimator whose strategy uses the rule's linear form (OS
// and TM: the pre-screen; VI: its screen; MSCA, IS: the vectorised decide loop) and both
// fidelities. (CA, GO and SO decide on the authors' running sums, which use no rule hook.)
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/presets.hpp>
#include <radar_extract/concepts.hpp>
#include <radar_extract/io/navtech_png.hpp>

#include "../../examples/custom_cfar/margin_threshold.hpp"
#include "cfar/reference/scans.hpp"
#include "support/data.hpp"

namespace cfar = radar_extract::cfar;
using radar_extract::point_cloud;

namespace {

using margin_bound = cfar::bound_rule_t<example::margin_threshold, cfar::square_law>;
static_assert(cfar::LinearRule<margin_bound> && cfar::MonotoneRule<margin_bound> &&
              !cfar::LevelRule<margin_bound>);

/// Points that differ, in order: azimuth, range and intensity exactly.
std::size_t mismatches(const point_cloud& a, const point_cloud& b) {
  std::size_t bad = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    if (a[i].azimuth_index != b[i].azimuth_index || a[i].range_m != b[i].range_m ||
        a[i].intensity != b[i].intensity)
      ++bad;
  return bad;
}

/// The preset `p` (estimator, window, gate) with the user rule, fast and per cell; the
/// margin b is `margin_byte`'s square-law power, T the preset's own scale.
template <class Preset, class Sample>
std::size_t check_equal(const Preset& p, const radar_extract::polar_scan<Sample>& scan,
                        cfar::fidelity mode, double margin_byte, const std::string& what) {
  using E = decltype(p.estimator);
  const example::margin_threshold rule{.scale = p.threshold.scale,
                                       .margin = cfar::square_law::power(margin_byte)};
  const cfar::detector<E, example::margin_threshold> fast{.estimator = p.estimator,
                                                          .threshold = rule,
                                                          .window = p.window,
                                                          .gate = p.gate,
                                                          .mode = mode};
  const cfar::detector<example::per_cell<E>, example::opaque_margin_threshold> definition{
      .estimator = {p.estimator},
      .threshold = {rule},
      .window = p.window,
      .gate = p.gate,
      .mode = mode};
  const point_cloud a = radar_extract::extract(fast, scan.view());
  const point_cloud b = radar_extract::extract(definition, scan.view());
  INFO(what << (mode == cfar::fidelity::paper ? " paper" : " as coded") << ", b = byte "
            << margin_byte << ": " << a.size() << " vs " << b.size() << " points");
  CHECK(mismatches(a, b) == 0);
  return b.size();
}

template <class Sample>
void check_all(const radar_extract::polar_scan<Sample>& scan, double margin_byte,
               const std::string& what) {
  using cfar::dataset;
  std::size_t points = 0;  // (the comparison must see detections)
  for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
    points += check_equal(cfar::presets::os(dataset::f2), scan, mode, margin_byte, what + " OS");
    points += check_equal(cfar::presets::tm(dataset::f2), scan, mode, margin_byte, what + " TM");
    points += check_equal(cfar::presets::vi(dataset::f2), scan, mode, margin_byte, what + " VI");
    points +=
        check_equal(cfar::presets::msca(dataset::f2), scan, mode, margin_byte, what + " MSCA");
    points += check_equal(cfar::presets::is(dataset::f2), scan, mode, margin_byte, what + " IS");
  }
  CHECK(points > 0);
}

}  // namespace

TEST_CASE("a user's linear rule T*Z + b equals the per-cell definition on random rows") {
  // radar-like rows (targets and plateaus: near ties) and uniform bytes; the Oxford geometry
#ifdef NDEBUG
  const std::size_t rows = 12;
#else
  const std::size_t rows = 3;  // sanitizer builds
#endif
  const auto like = radar_extract::test::radar_like_scan(rows, 1900, 0.0438, 0.0, 17U);
  const auto uniform = radar_extract::test::uniform_scan(rows / 2 + 1, 1900, 0.0438, 23U);
  for (const double b : {0.0, 40.0, 80.0}) {
    check_all(like, b, "radar-like");
    check_all(uniform, b, "uniform");
  }
  check_all(radar_extract::test::to_float(like), 60.0, "radar-like float");
}

TEST_CASE("a user's linear rule T*Z + b equals the per-cell definition on real Oxford scans") {
  const auto files = radar_extract::test::oxford_scan_files();
  if (files.empty()) return;
  REQUIRE(!files.empty());
#ifdef NDEBUG
  const std::size_t use = std::min<std::size_t>(files.size(), 2);
  const std::size_t rows = 100;
#else
  const std::size_t use = 1;   // sanitizer builds: one scan, 16 azimuths
  const std::size_t rows = 16;
#endif
  for (std::size_t f = 0; f < use; ++f) {
    const auto scan =
        radar_extract::test::first_rows(radar_extract::io::read_navtech_png(files[f]), rows);
    check_all(scan, 70.0, files[f].filename().string());
  }
}
