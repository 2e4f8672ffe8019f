// SPDX-License-Identifier: BSD-3-Clause
#include <array>
#include <cmath>

#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/is_level_table.hpp>
#include <radar_extract/cfar/detector_law.hpp>
#include <radar_extract/cfar/identity_law.hpp>

namespace cfar = radar_extract::cfar;
namespace detail = radar_extract::cfar::detail;

TEST_CASE("IS level table: x < below[c] exactly when v[x] < alpha * v[c] (<= if inclusive)") {
  for (const double alpha : {0.003, 0.075, 0.5, 1.0, 2.0}) {
    for (const auto* v : {&cfar::square_law::table(), &cfar::linear_law::table(),
                          &cfar::log_law::table(), &cfar::identity_law::table()}) {
      const detail::is_level_table t = detail::make_is_levels(*v, alpha);
      for (std::size_t c = 0; c < 256; ++c)
        for (std::size_t x = 0; x < 256; ++x)
          REQUIRE((x < t.below[c]) == ((*v)[x] < alpha * (*v)[c]));
      // the paper's clean cells: not above alpha*CUT
      const detail::is_level_table clean = detail::make_is_levels(*v, alpha, true);
      for (std::size_t c = 0; c < 256; ++c)
        for (std::size_t x = 0; x < 256; ++x)
          REQUIRE((x < clean.below[c]) == !((*v)[x] > alpha * (*v)[c]));
      if (t.affine) {
        for (std::size_t c = 0; c < 256; ++c)
          REQUIRE(t.below[c] == (c > t.shift ? c - t.shift : 0));
      }
    }
  }
}

TEST_CASE("IS level table: the square law at the presets' alphas is a byte shift") {
  // alpha = 0.003 is -25.2 dB, 25.2 half-dB bytes: cells 26 or more bytes below the CUT
  const detail::is_level_table f2 = detail::make_is_levels(cfar::square_law::table(), 0.003);
  CHECK(f2.affine);
  CHECK(f2.shift == static_cast<std::uint8_t>(std::floor(-10.0 * std::log10(0.003))));
  const detail::is_level_table f1 = detail::make_is_levels(cfar::square_law::table(), 0.075);
  CHECK(f1.affine);
  CHECK(f1.shift == static_cast<std::uint8_t>(std::floor(-10.0 * std::log10(0.075))));
  // alpha > 1 makes below[c] exceed c: no shift form
  CHECK_FALSE(detail::make_is_levels(cfar::square_law::table(), 2.0).affine);
}

TEST_CASE("IS level table cache follows the table and alpha") {
  const auto& a = detail::is_levels(cfar::square_law::table(), 0.003);
  CHECK(a.alpha == 0.003);
  CHECK(a.table == &cfar::square_law::table());
  const auto& b = detail::is_levels(cfar::linear_law::table(), 0.003);
  CHECK(b.table == &cfar::linear_law::table());
  const auto& c = detail::is_levels(cfar::linear_law::table(), 0.075);
  CHECK(c.alpha == 0.075);
  CHECK(c.below == detail::make_is_levels(cfar::linear_law::table(), 0.075).below);
  // the inclusive (paper) table is cached beside the strict one, not in its place
  const auto& d = detail::is_levels(cfar::linear_law::table(), 0.075, true);
  CHECK(d.inclusive);
  CHECK(d.below == detail::make_is_levels(cfar::linear_law::table(), 0.075, true).below);
  CHECK_FALSE(detail::is_levels(cfar::linear_law::table(), 0.075).inclusive);
}
