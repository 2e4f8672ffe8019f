// SPDX-License-Identifier: BSD-3-Clause
#include <filesystem>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/presets.hpp>
#include <radar_extract/concepts.hpp>
#include <radar_extract/io/navtech_png.hpp>

#include "cfar/reference/as_coded.hpp"
#include "cfar/reference/compare.hpp"
#include "cfar/reference/scans.hpp"
#include "support/data.hpp"

namespace cfar = radar_extract::cfar;
namespace ref = radar_extract::test::as_coded;
using radar_extract::point_cloud;
using radar_extract::polar_scan_view;
using radar_extract::test::cloud_mismatches;

static_assert(radar_extract::Extractor<cfar::ca_cfar, std::uint8_t> &&
              radar_extract::Extractor<cfar::ca_cfar, float>);
static_assert(radar_extract::Extractor<cfar::cago_cfar, std::uint8_t> &&
              radar_extract::Extractor<cfar::cago_cfar, float>);
static_assert(radar_extract::Extractor<cfar::caso_cfar, std::uint8_t> &&
              radar_extract::Extractor<cfar::caso_cfar, float>);
static_assert(radar_extract::Extractor<cfar::is_cfar, std::uint8_t> &&
              radar_extract::Extractor<cfar::is_cfar, float>);
static_assert(radar_extract::Extractor<cfar::vi_cfar, std::uint8_t> &&
              radar_extract::Extractor<cfar::vi_cfar, float>);
static_assert(radar_extract::Extractor<cfar::os_cfar, std::uint8_t> &&
              radar_extract::Extractor<cfar::os_cfar, float>);
static_assert(radar_extract::Extractor<cfar::tm_cfar, std::uint8_t> &&
              radar_extract::Extractor<cfar::tm_cfar, float>);
static_assert(radar_extract::Extractor<cfar::msca_cfar, std::uint8_t> &&
              radar_extract::Extractor<cfar::msca_cfar, float>);
static_assert(radar_extract::Extractor<cfar::bfar, std::uint8_t> &&
              radar_extract::Extractor<cfar::bfar, float>);

namespace {

/// The authors' parameters for a variant of Table I, spelled as their config does.
ref::params table_one(ref::kind k, cfar::dataset d) {
  const bool f1 = d == cfar::dataset::f1;
  ref::params p;
  switch (k) {
    case ref::kind::ca:
      p.threshold = f1 ? 35 : 55;
      break;
    case ref::kind::cago:
      p.threshold = f1 ? 25 : 50;
      break;
    case ref::kind::caso:
      p.threshold = f1 ? 400 : 3700;
      break;
    case ref::kind::is:
      p.threshold = f1 ? 15 : 5;
      p.alpha = f1 ? 0.075 : 0.003;
      p.n_ti = 43;
      break;
    case ref::kind::vi:
      p.threshold = f1 ? 400 : 2000;
      p.k_vi = 5;
      p.k_mr = 1.5;
      break;
    case ref::kind::os:
      p.threshold = f1 ? 120 : 1000;
      p.kstat = 50;
      break;
    case ref::kind::tm:
      p.threshold = f1 ? 100 : 1050;
      p.n1 = f1 ? 30 : 44;
      break;
    case ref::kind::msca:
      p.threshold = f1 ? 100 : 400;
      p.m = f1 ? 8 : 10;
      break;
    case ref::kind::bfar:
      p.threshold = f1 ? 15 : 12.5;
      p.static_threshold = f1 ? 0.15 : 0.3;
      break;
  }
  return p;
}

template <class Sample>
point_cloud run_preset(ref::kind k, cfar::dataset d, const polar_scan_view<Sample>& scan) {
  switch (k) {
    case ref::kind::ca:
      return radar_extract::extract(cfar::presets::ca(d), scan);
    case ref::kind::cago:
      return radar_extract::extract(cfar::presets::cago(d), scan);
    case ref::kind::caso:
      return radar_extract::extract(cfar::presets::caso(d), scan);
    case ref::kind::is:
      return radar_extract::extract(cfar::presets::is(d), scan);
    case ref::kind::vi:
      return radar_extract::extract(cfar::presets::vi(d), scan);
    case ref::kind::os:
      return radar_extract::extract(cfar::presets::os(d), scan);
    case ref::kind::tm:
      return radar_extract::extract(cfar::presets::tm(d), scan);
    case ref::kind::msca:
      return radar_extract::extract(cfar::presets::msca(d), scan);
    case ref::kind::bfar:
      return radar_extract::extract(cfar::presets::bfar(d), scan);
  }
  return {};
}

const std::vector<std::pair<ref::kind, const char*>> all_kinds = {
    {ref::kind::ca, "ca"}, {ref::kind::cago, "cago"}, {ref::kind::caso, "caso"},
    {ref::kind::is, "is"}, {ref::kind::vi, "vi"},     {ref::kind::os, "os"},
    {ref::kind::tm, "tm"}, {ref::kind::msca, "msca"}, {ref::kind::bfar, "bfar"}};

template <class Sample>
void check_equal(ref::kind k, const char* name, cfar::dataset d,
                 const polar_scan_view<Sample>& scan) {
  const point_cloud fast = run_preset(k, d, scan);
  const point_cloud plain = ref::run(k, table_one(k, d), scan);
  INFO(std::string(name) << (d == cfar::dataset::f1 ? " F1" : " F2") << ": fast " << fast.size()
                         << " points, reference " << plain.size());
  CHECK(plain.size() > 0);
  CHECK(cloud_mismatches(fast, plain) == 0);
}

}  // namespace

TEST_CASE("as-coded presets equal the plain port of the authors' code on random scans") {
  for (const auto d : {cfar::dataset::f1, cfar::dataset::f2}) {
    const double res = cfar::presets::resolution(d);
#ifdef NDEBUG
    const std::size_t rows = 12;
#else
    const std::size_t rows = 4;
#endif
    const auto scan = radar_extract::test::radar_like_scan(rows, 1900, res, -0.31, 7U);
    const auto fscan = radar_extract::test::to_float(scan);
    for (const auto& [k, name] : all_kinds) {
      check_equal(k, name, d, scan.view());
      check_equal(k, name, d, fscan.view());
    }
  }
}

TEST_CASE("as-coded presets equal the plain port on uniform bytes (exact-order variants)") {
  // Over the full 0..255 range the running sums carry large residues; CA/GO/SO/BFAR run
  // the authors' running sums in the same order and OS compares the same table values, so
  // they stay bit-identical even there.
  const auto scan = radar_extract::test::uniform_scan(6, 1900, 0.04381, 11U);
  for (const auto& entry : all_kinds) {
    const ref::kind k = entry.first;
    const std::string name = entry.second;
    if (k != ref::kind::ca && k != ref::kind::cago && k != ref::kind::caso &&
        k != ref::kind::bfar && k != ref::kind::os)
      continue;
    const point_cloud fast = run_preset(k, cfar::dataset::f2, scan.view());
    const point_cloud plain = ref::run(k, table_one(k, cfar::dataset::f2), scan.view());
    INFO(name);
    CHECK(cloud_mismatches(fast, plain) == 0);
  }
}

TEST_CASE("as-coded presets equal the plain port on real Oxford scans") {
  const auto files = radar_extract::test::oxford_scan_files();
  if (files.empty()) return;
  REQUIRE(!files.empty());
#ifdef NDEBUG
  const std::size_t use = std::min<std::size_t>(files.size(), 3);
  const std::size_t rows = 400;
#else
  const std::size_t use = 1;  // sanitizer builds: one scan, 40 azimuths
  const std::size_t rows = 40;
#endif
  for (std::size_t f = 0; f < use; ++f) {
    const auto scan =
        radar_extract::test::first_rows(radar_extract::io::read_navtech_png(files[f]), rows);
    for (const auto d : {cfar::dataset::f1, cfar::dataset::f2})
      for (const auto& [k, name] : all_kinds) check_equal(k, name, d, scan.view());
  }
}

TEST_CASE("presets carry Table I") {
  using cfar::dataset;
  CHECK(cfar::presets::ca(dataset::f1).threshold.scale == 35.0);
  CHECK(cfar::presets::tm(dataset::f2).estimator.n1 == 44);
  CHECK(cfar::presets::msca(dataset::f1).estimator.m == 8);
  CHECK(cfar::presets::os(dataset::f2).effective_window().guard == 0);
  CHECK(cfar::presets::ca(dataset::f2).effective_window().guard == 5);
  // BFAR's b: Table I prints 19.13 dB / 38.25 dB for the code's z_s = 0.15 / 0.3.
  CHECK(cfar::presets::bfar(dataset::f1).threshold.offset_db ==
        doctest::Approx(19.13).epsilon(1e-3));
  CHECK(cfar::presets::bfar(dataset::f2).threshold.offset_db == 38.25);
  const auto bound =
      cfar::presets::bfar(dataset::f1).threshold.bind(cfar::square_law{}, cfar::fidelity::as_coded);
  CHECK(bound.offset == doctest::Approx(std::pow(std::pow(10.0, 255.0 * 0.15 / 20.0), 2.0)));
}
