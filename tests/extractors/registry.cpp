// SPDX-License-Identifier: BSD-3-Clause
#include <doctest/doctest.h>

#include <radar_extract/extractors/presets.hpp>
#include <radar_extract/extractors/registry.hpp>

#include "extractors/reference/scans.hpp"

namespace rx = radar_extract;
namespace ex = rx::extractors;

TEST_CASE("the registry creates all 13 by name with both presets") {
  const auto names = ex::registry::builtin().names();
  CHECK(names == std::vector<std::string>{"ca", "cago", "caso", "is", "vi", "os", "tm", "msca",
                                          "bfar", "kstrong", "cen2018", "cen2019", "cfear"});
  const auto scan = rx::test::random_scan(40, 1500, 3, 0.04381, -0.31);
  for (const auto& n : names) {
    for (const auto* preset : {"paper-F1", "paper-F2"}) {
      const auto x = ex::make_extractor(n, preset);
      CHECK(x.name() == n);
      const auto cloud = rx::extract(x, scan.view());
      CHECK(cloud.size() > 0);
    }
  }
}

TEST_CASE("registry objects equal the compile-time types") {
  const auto scan = rx::test::random_scan(30, 1200, 5, 0.0596, -0.31);
  const auto a = rx::extract(ex::make_extractor("cfear", "paper-F1"), scan.view());
  const auto b = rx::extract(ex::presets::cfear_filter(rx::cfar::dataset::f1), scan.view());
  CHECK(a.points == b.points);
  const auto c = rx::extract(ex::make_extractor("os", "paper-F2"), scan.view());
  const auto d = rx::extract(rx::cfar::presets::os(rx::cfar::dataset::f2), scan.view());
  CHECK(c.points == d.points);
  const auto x = ex::make_extractor("kstrong", "paper-F2", {{"k", "7"}, {"fidelity", "paper"}});
  REQUIRE(x.target<ex::k_strongest>() != nullptr);
  CHECK(x.target<ex::k_strongest>()->k == 7);
  CHECK(x.target<ex::k_strongest>()->mode == ex::fidelity::paper);
}

TEST_CASE("presets carry Table I values and can be listed") {
  const auto f1 = ex::registry::builtin().resolve("cen2018", "paper-F1");
  CHECK(f1[0] == std::pair<std::string, std::string>{"sigma", "10"});
  CHECK(f1[1] == std::pair<std::string, std::string>{"zq", "2.75"});
  const auto f2 = ex::registry::builtin().resolve("cen2019", "paper-F2");
  CHECK(f2[0].second == "300");
  CHECK(ex::registry::builtin().resolve("kstrong", "paper-F1")[0].second == "5");
  CHECK(ex::registry::builtin().resolve("ca", "paper-F2")[0].second == "55");
}

TEST_CASE("bad names, presets and parameters are named in the error") {
  CHECK_THROWS_WITH_AS((void)ex::make_extractor("cfar"), doctest::Contains("valid names: ca, cago"),
                       rx::input_error);
  CHECK_THROWS_WITH_AS((void)ex::make_extractor("ca", "paper-F3"), doctest::Contains("paper-F1"),
                       rx::input_error);
  CHECK_THROWS_WITH_AS((void)ex::make_extractor("cfear", "", {{"radius", "1"}}),
                       doctest::Contains("cfear.radius"), rx::input_error);
  CHECK_THROWS_WITH_AS((void)ex::make_extractor("cfear", "", {{"radius", "1"}}),
                       doctest::Contains("k, z_min, r, f"), rx::input_error);
  CHECK_THROWS_WITH_AS((void)ex::make_extractor("kstrong", "", {{"k", "three"}}),
                       doctest::Contains("kstrong.k"), rx::input_error);
  CHECK_THROWS_WITH_AS((void)ex::make_extractor("kstrong", "", {{"k", "-3"}}),
                       doctest::Contains("kstrong.k: '-3' is negative"), rx::input_error);
  CHECK_THROWS_WITH_AS((void)ex::make_extractor("cfear", "", {{"r", "-1"}}),
                       doctest::Contains("cfear.r"), rx::input_error);
  CHECK_THROWS_WITH_AS((void)ex::make_extractor("tm", "paper-F1", {{"n1", "60"}}),
                       doctest::Contains("n1"), rx::input_error);
  CHECK_THROWS_WITH_AS((void)ex::make_extractor("ca", "", {{"fidelity", "textbook"}}),
                       doctest::Contains("ca.fidelity"), rx::input_error);
  CHECK_THROWS_WITH_AS((void)ex::parse_key_values({"k"}), doctest::Contains("KEY=VALUE"),
                       rx::input_error);
  CHECK(ex::parse_key_values({"k=3", "fidelity=paper"}).size() == 2);
}

namespace {
struct every_tenth {
  std::size_t step = 10;
  template <rx::ScanSample S>
  void extract(const rx::polar_scan_view<S>& scan, rx::point_cloud& out) const {
    for (std::size_t a = 0; a < scan.azimuth_count; a += step)
      out.push_back(rx::make_point(1.0, scan.azimuths_rad[a], scan.timestamps_us[a],
                                   static_cast<std::uint32_t>(a), 0.0F));
  }
};
}  // namespace

TEST_CASE("users can register their own extractor type") {
  ex::registry reg;
  reg.add<every_tenth>(
      "tenth", "one point every step azimuths", {}, {},
      {ex::count_parameter<every_tenth>("step", "azimuth step", &every_tenth::step)});
  const auto scan = rx::test::random_scan(40, 100, 1);
  CHECK(rx::extract(reg.make("tenth", "", {{"step", "20"}}), scan.view()).size() == 2);
  CHECK_THROWS_AS((void)reg.make("tenth", "paper-F1"), rx::input_error);
}

TEST_CASE("a user's detector registers with the parameters its policies declare") {
  // OS's estimator with BFAR's affine rule: no table written for it anywhere.
  using os_affine = rx::cfar::detector<rx::cfar::order_statistic, rx::cfar::affine_threshold>;
  ex::registry r;
  r.add<os_affine>("os_affine", "OS with an affine threshold", {}, {});
  std::vector<std::string> names;
  for (const auto& p : r.entry("os_affine").parameters) names.push_back(p.first);
  CHECK(names == std::vector<std::string>{"threshold", "offset_db", "static_threshold", "guard",
                                          "cells", "width", "min_range", "max_range", "fidelity",
                                          "k"});
  const auto x =
      r.make("os_affine", "", {{"k", "7"}, {"static_threshold", "0.2"}, {"width", "41"}});
  REQUIRE(x.target<os_affine>() != nullptr);
  CHECK(x.target<os_affine>()->estimator.k == 7);
  CHECK(x.target<os_affine>()->threshold.offset_db == doctest::Approx(25.5));
  CHECK(x.target<os_affine>()->window.cells == 20);
  CHECK_THROWS_WITH_AS((void)r.make("os_affine", "paper-F1"), doctest::Contains("no such preset"),
                       rx::input_error);
  CHECK_THROWS_WITH_AS((void)r.make("os_affine", "", {{"k", "-1"}}),
                       doctest::Contains("os_affine.k"), rx::input_error);
}

TEST_CASE("every built-in CFAR lists the shared parameters, then its estimator's") {
  const std::vector<std::string> shared{"threshold", "guard",     "cells",   "width",
                                        "min_range", "max_range", "fidelity"};
  const std::vector<std::pair<std::string, std::vector<std::string>>> own{
      {"ca", {}},
      {"cago", {}},
      {"caso", {}},
      {"is", {"alpha", "n_ti", "interferers", "literal"}},
      {"vi", {"k_vi", "k_mr"}},
      {"os", {"k"}},
      {"tm", {"n1", "n2"}},
      {"msca", {"m"}}};
  for (const auto& entry : own) {
    const std::string& name = entry.first;  // not a structured binding: CAPTURE is a lambda
    const std::vector<std::string>& extra = entry.second;
    CAPTURE(name);
    std::vector<std::string> expected = shared;
    expected.insert(expected.end(), extra.begin(), extra.end());
    std::vector<std::string> names;
    for (const auto& p : ex::registry::builtin().entry(name).parameters) names.push_back(p.first);
    CHECK(names == expected);
  }
}
