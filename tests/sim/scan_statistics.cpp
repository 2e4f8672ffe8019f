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

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <radar_extract/io/cartesian_render.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/io/png_image.hpp>
#include <radar_extract/sim/dataset.hpp>

#include "support/data.hpp"

TEST_CASE("sim scan_statistics: compare_statistics bands") {
  sim::scan_statistics a, b;
  a.k_strongest_points = 100;
  b.k_strongest_points = 120;
  sim::scan_statistics s;
  s.k_strongest_points = 160;
  const auto bands = sim::compare_statistics({a, b}, {s});
  const auto it = std::find_if(bands.begin(), bands.end(),
                               [](const auto& x) { return x.name == "K-strongest points"; });
  REQUIRE(it != bands.end());
  CHECK(it->real_mean == 110.0);
  // sigma = 10, so 3 sigma = 30 beats 25 % of the mean (27.5).
  CHECK(it->lo == doctest::Approx(100.0 - 30.0));
  CHECK(it->hi == doctest::Approx(120.0 + 30.0));
  CHECK_FALSE(it->inside());
  CHECK_THROWS_AS((void)sim::compare_statistics({}, {s}), input_error);
}

TEST_CASE("sim scan_statistics: simulated Oxford-profile scans match the real oxford_tiny scans") {
  const auto files = test::oxford_scan_files();
  if (files.empty()) return;
  REQUIRE(files.size() == 11);
  std::vector<sim::scan_statistics> real, simulated;
  for (const auto& f : files)
    real.push_back(sim::compute_scan_statistics(io::read_navtech_png(f).view()));
  // The built-in sim-oxford sequence, scans spread over its first 400 m.
  auto spec = sim::dataset("sim-oxford").sequences.at(0).spec;
  spec.drive.length_m = 400.0;
  sim::sequence seq(spec);
#ifdef NDEBUG
  const std::size_t n = 8;
#else
  const std::size_t n = 4;  // Debug / sanitizer builds: fewer scans
#endif
  sim::simulated_scan s;
  for (std::size_t k = 0; k < n; ++k) {
    seq.render(5 + k * (seq.size() - 6) / n, s);
    simulated.push_back(sim::compute_scan_statistics(s.scan.view()));
    if (k == 1) {
      io::cartesian_render_options o;
      o.metres_per_pixel = 0.3;
      o.extent_m = 75.0;
      o.contrast.white_level = 110.0;
      io::write_png(test::output_dir() / "sim_oxford_cartesian.png",
                    io::render_cartesian(s.scan.view(), o));
      io::write_png(test::output_dir() / "real_oxford_cartesian.png",
                    io::render_cartesian(io::read_navtech_png(files[0]).view(), o));
    }
  }
  const auto bands = sim::compare_statistics(real, simulated);
  std::ofstream md(test::output_dir() / "sim_realism.md");
  md << "| statistic | real mean | real min-max | band | simulated mean |\n|---|---|---|---|---|\n";
  for (const auto& b : bands) {
    md << "| " << b.name << " | " << b.real_mean << " | " << b.real_min << " - " << b.real_max
       << " | " << b.lo << " - " << b.hi << " | " << b.sim_mean << " |\n";
    INFO(b.name << ": simulated " << b.sim_mean << ", band [" << b.lo << ", " << b.hi << "]");
    CHECK(b.inside());
  }
}
