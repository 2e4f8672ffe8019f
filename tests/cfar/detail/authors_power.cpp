// SPDX-License-Identifier: BSD-3-Clause
// The authors' float powers (detail/authors_power.hpp; bit-exact against OpenCV in
// tests/oracle) against the exact powers: the tie band outside which the detector keeps its
// exact decision must contain every cell the two tests decide differently.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/authors_power.hpp>
#include <radar_extract/units.hpp>

namespace detail = radar_extract::cfar::detail;

TEST_CASE("the authors' powers lie within 5e-6 of 10^(b/10) and rise with the byte") {
  const auto& f = detail::authors_square_law_powers();
  double worst = 0.0;
  for (std::size_t b = 0; b < 256; ++b) {
    const double exact = std::pow(10.0, static_cast<double>(b) / 10.0);
    worst = std::max(worst, std::abs(static_cast<double>(f[b]) / exact - 1.0));
    if (b > 0) CHECK(f[b] > f[b - 1]);
    CHECK(f[b] == detail::authors_square_law_power(static_cast<float>(b)));
  }
  MESSAGE("largest relative difference " << worst);
  CHECK(worst > 0.0);  // they are not the exact powers
  CHECK(worst < 5e-6);
}

TEST_CASE("outside authors_tie_band the authors' float test decides like the exact one") {
  namespace units = radar_extract::units;
  const auto& f = detail::authors_square_law_powers();
  const auto& v = units::byte_lookup<units::domain::square_law_power>();
  // exact byte-step thresholds (ties), the presets' scales and scales between
  const double scales[] = {1.0, 10.0, 100.0, 1000.0, 120.0, 1050.0, 0.5, 3.0, 31.622776601683793};
  std::size_t differ = 0;
  std::size_t in_band = 0;
  for (const double t : scales) {
    for (std::size_t b = 0; b < 256; ++b) {
      for (std::size_t l = 0; l < 256; ++l) {
        const double s = t * v[l];
        const bool exact = v[b] > s;
        const bool authors = detail::authors_exceeds_scaled(f[b], f[l], t);
        const bool near =
            std::abs(v[b] - s) <= detail::authors_tie_band * std::max(std::abs(v[b]), std::abs(s));
        in_band += near ? 1U : 0U;
        if (exact != authors) {
          ++differ;
          CHECK_MESSAGE(near, "T = " << t << ", CUT byte " << b << ", Z byte " << l);
        }
      }
    }
  }
  MESSAGE(differ << " of " << in_band << " cells in the band decided otherwise");
  CHECK(differ > 0);  // the emulation matters (T = 1000: 30 byte steps)
}
