// SPDX-License-Identifier: BSD-3-Clause
// Contract tests shared by all 13 extractors (the nine CFAR aliases and the four others):
// one TEST_CASE_TEMPLATE harness over the compile-time types with their F2 presets.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include <radar_extract/extractors/presets.hpp>
#include <radar_extract/extractors/registry.hpp>

#include "extractors/reference/scans.hpp"

namespace rx = radar_extract;
namespace ex = rx::extractors;
using rx::cfar::dataset;

namespace {

/// Per type: the preset used and how a single target shows up.
template <class X>
struct contract_traits {
  static X make() {
    if constexpr (std::is_same_v<X, rx::cfar::ca_cfar>) return rx::cfar::presets::ca(dataset::f2);
    if constexpr (std::is_same_v<X, rx::cfar::cago_cfar>)
      return rx::cfar::presets::cago(dataset::f2);
    if constexpr (std::is_same_v<X, rx::cfar::caso_cfar>)
      return rx::cfar::presets::caso(dataset::f2);
    if constexpr (std::is_same_v<X, rx::cfar::is_cfar>) return rx::cfar::presets::is(dataset::f2);
    if constexpr (std::is_same_v<X, rx::cfar::vi_cfar>) return rx::cfar::presets::vi(dataset::f2);
    if constexpr (std::is_same_v<X, rx::cfar::os_cfar>) return rx::cfar::presets::os(dataset::f2);
    if constexpr (std::is_same_v<X, rx::cfar::tm_cfar>) return rx::cfar::presets::tm(dataset::f2);
    if constexpr (std::is_same_v<X, rx::cfar::msca_cfar>)
      return rx::cfar::presets::msca(dataset::f2);
    if constexpr (std::is_same_v<X, rx::cfar::bfar>) return rx::cfar::presets::bfar(dataset::f2);
    if constexpr (std::is_same_v<X, ex::cen2018>) return ex::presets::c18(dataset::f2);
    if constexpr (std::is_same_v<X, ex::cfear>) return ex::presets::cfear_filter(dataset::f2);
    if constexpr (std::is_same_v<X, ex::k_strongest>) {
      auto k = ex::presets::kstrong(dataset::f2);
      k.k = 1;  // one point per azimuth, so a one-azimuth target is one point
      return k;
    }
    if constexpr (std::is_same_v<X, ex::cen2019>) {
      auto c = ex::presets::c19(dataset::f2);
      c.l_max = 3;  // just the target's regions (noise regions would follow)
      return c;
    }
  }
  /// Azimuths the target covers (C19 needs adjacent regions, CFEAR a 2-D cluster).
  static constexpr std::size_t target_rows =
      std::is_same_v<X, ex::cen2019> || std::is_same_v<X, ex::cfear> ? 3 : 1;
  /// Points expected from the target: one per covered azimuth for C19, else one.
  static constexpr std::size_t expected = std::is_same_v<X, ex::cen2019> ? 3 : 1;
  static constexpr bool interpolated_time = std::is_same_v<X, ex::cfear>;
  /// C19's argmax of H down-weights the strong gradients on a target's edge azimuths, so its
  /// point may sit two bins off the intensity peak there.
  static constexpr double range_tolerance_bins = std::is_same_v<X, ex::cen2019> ? 2.0 : 1.0;
  /// The preset as shipped (the target tests trim K-strongest's k and C19's l_max).
  static X full() {
    X x = make();
    if constexpr (std::is_same_v<X, ex::cen2019>) x.l_max = 300;
    return x;
  }
  /// For the rotation test: CFEAR's as-coded grid (truncation toward zero, centres 0.25 m
  /// off for negative coordinates) is not rotation invariant; its paper grid is, for 90 deg.
  static X rotatable() {
    X x = make();
    if constexpr (std::is_same_v<X, ex::cfear>) x.mode = ex::fidelity::paper;
    return x;
  }
};

constexpr std::size_t rows = 400;
constexpr std::size_t bins = 1900;
constexpr double res = 0.04381;
constexpr std::size_t target_row = 101;
constexpr std::size_t target_bin = 118;  // 5.17 m: inside one CFEAR grid cell

rx::polar_scan<std::uint8_t> target_scan(std::size_t covered_rows) {
  rx::polar_scan<std::uint8_t> scan(rows, bins, res, 0.0);
  for (std::size_t a = 0; a < rows; ++a)
    scan.timestamps_us()[a] = 5000000 + static_cast<std::int64_t>(a) * 625;
  for (auto& v : scan.samples()) v = 80;  // flat floor: below K-strongest's z_min, above BFAR's b
  const std::size_t first = target_row - covered_rows / 2;
  for (std::size_t a = first; a < first + covered_rows; ++a) {
    scan.at(a, target_bin - 2) = 120;
    scan.at(a, target_bin - 1) = 200;
    scan.at(a, target_bin) = 230;
    scan.at(a, target_bin + 1) = 200;
    scan.at(a, target_bin + 2) = 120;
  }
  return scan;
}

rx::polar_scan<std::uint8_t> rotate_rows(const rx::polar_scan<std::uint8_t>& in, std::size_t m) {
  rx::polar_scan<std::uint8_t> out = in;
  for (std::size_t a = 0; a < in.azimuth_count(); ++a) {
    const auto src = in.row(a);
    auto dst = out.row((a + m) % in.azimuth_count());
    std::copy(src.begin(), src.end(), dst.begin());
  }
  return out;
}

}  // namespace

#define RX_ALL_13                                                                   \
  rx::cfar::ca_cfar, rx::cfar::cago_cfar, rx::cfar::caso_cfar, rx::cfar::is_cfar,   \
      rx::cfar::vi_cfar, rx::cfar::os_cfar, rx::cfar::tm_cfar, rx::cfar::msca_cfar, \
      rx::cfar::bfar, ex::k_strongest, ex::cen2018, ex::cen2019, ex::cfear

TEST_CASE_TEMPLATE("contract: empty and all-zero scans give no points", X, RX_ALL_13) {
  const X x = contract_traits<X>::make();
  const rx::polar_scan<std::uint8_t> empty(0, bins, res);
  CHECK(rx::extract(x, empty.view()).empty());
  const rx::polar_scan<std::uint8_t> zero(rows, bins, res);
  CHECK(rx::extract(x, zero.view()).empty());
  const rx::polar_scan<float> zero_f(rows, bins, res);
  CHECK(rx::extract(x, zero_f.view()).empty());
}

TEST_CASE_TEMPLATE("contract: one strong target in flat noise is found once, in place", X,
                   RX_ALL_13) {
  using T = contract_traits<X>;
  const X x = T::make();
  const auto scan = target_scan(T::target_rows);
  const auto cloud = rx::extract(x, scan.view());
  REQUIRE(cloud.size() == T::expected);
  for (const auto& p : cloud) {
    CHECK(std::abs(p.range_m - static_cast<double>(target_bin) * res) <=
          T::range_tolerance_bins * res + 1e-9);
    CHECK(p.azimuth_index + 1 >= target_row);
    CHECK(p.azimuth_index <= target_row + 1);
  }
}

TEST_CASE_TEMPLATE("contract: rotating the rows rotates the points", X, RX_ALL_13) {
  using T = contract_traits<X>;
  const X x = T::rotatable();
  const auto scan = target_scan(T::target_rows);
  const std::size_t m = 100;
  const auto a = rx::test::sorted_points(rx::extract(x, scan.view()));
  const auto b = rx::test::sorted_points(rx::extract(x, rotate_rows(scan, m).view()));
  REQUIRE(a.size() == b.size());
  REQUIRE(!a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    // CFEAR's bracketing index may flip at an exact azimuth boundary; the angle is checked below.
    const auto shifted = static_cast<long>((a[i].azimuth_index + m) % rows);
    CHECK(std::abs(shifted - static_cast<long>(b[i].azimuth_index)) <=
          (T::interpolated_time ? 1 : 0));
    CHECK(b[i].range_m == doctest::Approx(a[i].range_m).epsilon(1e-5));
    double d =
        b[i].azimuth_rad - a[i].azimuth_rad - static_cast<double>(m) * 2 * std::numbers::pi / rows;
    d = std::remainder(d, 2 * std::numbers::pi);
    CHECK(std::abs(d) < 1e-5);
  }
}

TEST_CASE_TEMPLATE("contract: no NaN, timestamps from the azimuths, deterministic", X, RX_ALL_13) {
  using T = contract_traits<X>;
  const X x = T::full();
  for (unsigned seed = 1; seed <= 2; ++seed) {
    const auto scan = rx::test::random_scan(rows, bins, seed, res, -0.31);
    const auto cloud = rx::extract(x, scan.view());
    CHECK(cloud.size() > 0);
    const auto t = scan.timestamps_us();
    for (const auto& p : cloud) {
      REQUIRE(std::isfinite(p.range_m));
      REQUIRE(std::isfinite(p.x_m));
      REQUIRE(std::isfinite(p.y_m));
      REQUIRE(std::isfinite(p.azimuth_rad));
      REQUIRE(p.azimuth_index < rows);
      if (T::interpolated_time) {
        const std::size_t nxt = std::min<std::size_t>(p.azimuth_index + 1, rows - 1);
        CHECK(p.timestamp_us >= t[p.azimuth_index]);
        CHECK(p.timestamp_us <= t[nxt]);
      } else {
        CHECK(p.timestamp_us == t[p.azimuth_index]);
        CHECK(p.azimuth_rad == scan.azimuths_rad()[p.azimuth_index]);
      }
    }
    CHECK(rx::extract(x, scan.view()).points == cloud.points);
  }
}

TEST_CASE("contract: real Oxford point counts per extractor stay in a plausible band") {
  const auto scans = rx::test::oxford_scans(rx::test::heavy_count());
  if (scans.empty()) return;
  const auto& reg = ex::registry::builtin();
  for (const auto& name : reg.names()) {
    for (const char* preset : {"paper-F1", "paper-F2"}) {
      const auto x = reg.make(name, preset);
      std::size_t total = 0;
      for (const auto& s : scans) total += rx::extract(x, s.view()).size();
      const double mean = static_cast<double>(total) / static_cast<double>(scans.size());
      MESSAGE(name << " " << std::string(preset) << ": " << mean << " points per scan");
      CHECK(mean >= 100.0);
      CHECK(mean <= 6000.0);
    }
  }
}
