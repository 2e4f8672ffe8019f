// SPDX-License-Identifier: BSD-3-Clause
#include <doctest/doctest.h>

#include <radar_extract/extractors/presets.hpp>
#include <radar_extract/extractors/registry_json.hpp>

namespace rx = radar_extract;
namespace ex = rx::extractors;

TEST_CASE("extractors from JSON configurations") {
  const auto j = nlohmann::json::parse(
      R"({"extractor": "cfear", "preset": "paper-F1", "parameters": {"k": 12, "r": 0.75, "fidelity": "paper"}})");
  const auto x = ex::make_extractor(j);
  REQUIRE(x.target<ex::cfear>() != nullptr);
  CHECK(x.target<ex::cfear>()->k == 12);
  CHECK(x.target<ex::cfear>()->r == doctest::Approx(0.75));
  CHECK(x.target<ex::cfear>()->z_min == doctest::Approx(0.25));
  const auto m = ex::make_extractor(
      nlohmann::json::parse(R"({"extractor": "cen2018", "parameters": {"multipath": true}})"));
  CHECK(m.target<ex::cen2018>()->remove_multipath);
}

TEST_CASE("bad JSON configurations name the key") {
  CHECK_THROWS_WITH_AS((void)ex::make_extractor(nlohmann::json::parse(R"({"name": "ca"})")),
                       doctest::Contains("config.name"), rx::input_error);
  CHECK_THROWS_WITH_AS((void)ex::make_extractor(nlohmann::json::parse(
                           R"({"extractor": "os", "parameters": {"k": [1]}})")),
                       doctest::Contains("parameters.k"), rx::input_error);
  CHECK_THROWS_WITH_AS((void)ex::make_extractor(nlohmann::json::parse(
                           R"({"extractor": "os", "parameters": {"k": 2.5}})")),
                       doctest::Contains("os.k"), rx::input_error);
}
