// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/sim/random.hpp>
#include <radar_extract/sim/scan_statistics.hpp>

using namespace radar_extract;

namespace {
// Plain reference: sort the band's bytes and take the lower q-quantile.
double sorted_quantile(std::vector<int> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::floor(q * static_cast<double>(v.size() - 1)))];
}
}  // namespace

TEST_CASE("sim scan_statistics: histogram quantiles and fractions equal a plain reference") {
  polar_scan<std::uint8_t> s(40, 2000, 0.05, -0.31);
  sim::random_stream r(4);
  for (auto& b : s.samples())
    b = static_cast<std::uint8_t>(std::min(255.0, 30.0 * r.exponential()));
  const auto st = sim::compute_scan_statistics(s.view());
  REQUIRE(st.bands.size() == 6);
  for (const auto& band : st.bands) {
    std::vector<int> v;
    for (std::size_t a = 0; a < 40; ++a)
      for (std::size_t j = 0; j < 2000; ++j) {
        const double range = static_cast<double>(j) * 0.05 - 0.31;
        if (range >= band.lo_m && range < band.hi_m) v.push_back(s.at(a, j));
      }
    REQUIRE_FALSE(v.empty());
    CHECK(band.median == sorted_quantile(v, 0.5));
    CHECK(band.p90 == sorted_quantile(v, 0.9));
    CHECK(band.p99 == sorted_quantile(v, 0.99));
  }
  std::size_t cells = 0, above = 0, runs = 0, run_cells = 0;
  for (std::size_t a = 0; a < 40; ++a) {
    bool in_run = false;
    for (std::size_t j = 0; j < 2000; ++j) {
      const double range = static_cast<double>(j) * 0.05 - 0.31;
      if (range < 2.0 || range >= 80.0) continue;
      ++cells;
      const bool hit = s.at(a, j) / 255.0 > 0.35;
      above += hit ? 1U : 0U;
      if (hit) {
        ++run_cells;
        if (!in_run) ++runs;
      }
      in_run = hit;
    }
  }
  CHECK(st.fraction_above_035 ==
        doctest::Approx(static_cast<double>(above) / static_cast<double>(cells)));
  CHECK(st.mean_run_bins ==
        doctest::Approx(static_cast<double>(run_cells) / static_cast<double>(runs)));
  CHECK(st.noise_trend_byte == st.noise_far_byte - st.noise_near_byte);
}
