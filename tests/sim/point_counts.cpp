// SPDX-License-Identifier: BSD-3-Clause
// Target 1 of the simulator calibration (docs/simulator.md): with the paper presets, the
// 13 extractors' mean points per scan on sim-F1 and sim-F2 against Table I's "Avg # Points".
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/extractors/presets.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/sim/dataset.hpp>
#include <radar_extract/sim/point_count_survey.hpp>

#include "support/data.hpp"

using namespace radar_extract;

namespace {

/// Plain reference, per azimuth: how many bins of the paper's 2-80 m gate reach `floor_byte`.
std::vector<std::size_t> strong_bins_per_azimuth(const polar_scan_view<std::uint8_t>& scan,
                                                 int floor_byte) {
  std::vector<std::size_t> n(scan.azimuth_count, 0);
  for (std::size_t a = 0; a < scan.azimuth_count; ++a)
    for (std::size_t j = 0; j < scan.bin_count; ++j) {
      const double r = static_cast<double>(j) * scan.range_resolution + scan.range_offset;
      if (r >= 2.0 && r <= 80.0 && scan.at(a, j) >= floor_byte) ++n[a];
    }
  return n;
}

#ifdef NDEBUG  // the surveys run in Release only (see below)
/// A few scans of every testing sequence (the full study uses all of them), spread over each
/// sequence as `sim_statistics --scans` spreads them, so the test holds docs/simulator.md's
/// table.
sim::point_count_survey survey(const std::string& name, cfar::dataset firmware,
                               std::size_t per_sequence) {
  sim::point_count_survey s(firmware);
  sim::simulated_scan scan;
  for (const auto& spec : sim::dataset(name).of(sim::split::testing)) {
    sim::sequence seq(spec);
    const std::size_t n = std::min(per_sequence, seq.size());
    for (std::size_t k = 0; k < n; ++k) {
      seq.render(k * seq.size() / n + seq.size() / (2 * n), scan);
      s.add(scan.scan.view());
    }
  }
  return s;
}

/// The extractors named in `met` within 15 % of Table I, every other one within `tolerance`.
void check_against_table_i(const sim::point_count_survey& s, double tolerance,
                           const std::vector<std::string>& met) {
  for (std::size_t k = 0; k < sim::paper_point_counts.size(); ++k) {
    const std::string name(sim::paper_point_counts[k].extractor);
    const bool held = std::find(met.begin(), met.end(), name) != met.end();
    INFO(name << ": " << s.mean(k) << " points per scan, Table I "
              << sim::paper_points(name, s.firmware()));
    CHECK(std::abs(s.relative_error(k)) <= (held ? 0.15 : tolerance));
  }
  CHECK(s.within(0.15) >= met.size());
}
#endif

}  // namespace

TEST_CASE("sim point counts: Table I values are looked up by registry name") {
  CHECK(sim::paper_points("kstrong", cfar::dataset::f1) == 1498.0);
  CHECK(sim::paper_points("cen2019", cfar::dataset::f2) == 251.0);
  CHECK_THROWS_AS((void)sim::paper_points("cfar", cfar::dataset::f2), input_error);
  sim::point_count_survey empty(cfar::dataset::f2);
  CHECK_THROWS_AS((void)empty.mean(0), input_error);
}

// Where the points lie (docs/simulator.md, "The statistics behind the four misses"): every point
// is counted once, in its calibration band or outside 2-80 m. K-strongest's as-coded gate tests
// bins from int(2 m / resolution), so on Boreas (-0.31 m offset) a bin at 1.79 m is kept and
// counted outside the bands.
TEST_CASE("sim point counts: points per scan by range band, on a hand-built F2 scan") {
  polar_scan<std::uint8_t> scan(8, 3360, 0.04381, -0.31);
  // Row 0: one strong bin at 1.79 m (bin 48), 5.04 m (122) and 15.02 m (350); row 1: 30.01 m
  // (692) and 50.03 m (1149); row 2: 85.1 m (1950), beyond the gate.
  for (const std::size_t j : {std::size_t{48}, std::size_t{122}, std::size_t{350}})
    scan.at(0, j) = 200;
  scan.at(1, 692) = 200;
  scan.at(1, 1149) = 200;
  scan.at(2, 1950) = 200;
  sim::point_count_survey s(cfar::dataset::f2);
  s.add(scan.view());
  s.add(scan.view());
  std::size_t k = 0;
  while (sim::paper_point_counts[k].extractor != "kstrong") ++k;
  CHECK(s.mean(k) == doctest::Approx(5.0));
  for (std::size_t band = 0; band < 4; ++band) CHECK(s.band_mean(k, band) == doctest::Approx(1.0));
  CHECK(s.band_mean(k, 4) == doctest::Approx(1.0));  // the 1.79 m bin
  for (std::size_t e = 0; e < sim::paper_point_counts.size(); ++e) {
    double sum = 0.0;
    for (std::size_t band = 0; band <= 4; ++band) sum += s.band_mean(e, band);
    INFO(sim::paper_point_counts[e].extractor);
    CHECK(sum == doctest::Approx(s.mean(e)));
  }
  CHECK_THROWS_AS((void)sim::point_count_survey(cfar::dataset::f1).band_mean(0, 0), input_error);
}

// The independent check behind docs/simulator.md's "K-strongest on F2": K-strongest keeps
// min(k, n) bins per azimuth, n the bins >= z_min in the gate, so its count is set by one scene
// statistic, the share of azimuths with k such bins. Table I's 750 (F2, k = 3) within +15 %
// allows at most 862 / 1200 = 71.9 % of azimuths to have 3; the one real F2 frame has 95.8 %,
// so any scan that looks like it gives >= 1149 points. The simulator is held to the frame's
// statistic, not to Table I, for this extractor.
TEST_CASE(
    "sim point counts: K-strongest's F2 count is the real frame's share of saturated azimuths") {
  const auto dir = test::data_dir("boreas_rt_frame");
  if (!dir) return;
  const auto frame = io::read_navtech_png(*dir / "test_frame.png");
  REQUIRE(frame.view().range_resolution == doctest::Approx(0.04381));
  const auto kstrong = extractors::presets::kstrong(cfar::dataset::f2);
  REQUIRE(kstrong.k == 3);
  const int floor_byte = 90;  // z = b/255 >= 0.35
  CHECK_FALSE(kstrong.passes(floor_byte - 1));
  CHECK(kstrong.passes(floor_byte));
  const auto n = strong_bins_per_azimuth(frame.view(), floor_byte);
  std::size_t kept = 0, saturated = 0;
  for (const auto c : n) {
    kept += std::min<std::size_t>(c, kstrong.k);
    saturated += c >= kstrong.k ? 1U : 0U;
  }
  point_cloud cloud;
  kstrong.extract(frame.view(), cloud);
  CHECK(cloud.size() == kept);  // the library's count is the plain rule's
  const double share = static_cast<double>(saturated) / static_cast<double>(n.size());
  const double allowed = 1.15 * sim::paper_points("kstrong", cfar::dataset::f2) /
                         static_cast<double>(kstrong.k * n.size());
  INFO("real frame: " << cloud.size() << " points, " << 100.0 * share
                      << " % saturated azimuths; Table I + 15 % allows " << 100.0 * allowed
                      << " %");
  CHECK(share > allowed + 0.2);  // the frame itself is far outside Table I's band
#ifdef NDEBUG  // and sim-F2, 2 scans per testing sequence, has the frame's share (±5 points)
  std::size_t sim_saturated = 0, sim_azimuths = 0;
  sim::simulated_scan scan;
  for (const auto& spec : sim::dataset("sim-F2").of(sim::split::testing)) {
    sim::sequence seq(spec);
    for (std::size_t k = 0; k < 2; ++k) {
      seq.render(k * seq.size() / 2 + seq.size() / 4, scan);
      for (const auto c : strong_bins_per_azimuth(scan.scan.view(), floor_byte)) {
        sim_saturated += c >= kstrong.k ? 1U : 0U;
        ++sim_azimuths;
      }
    }
  }
  const double sim_share = static_cast<double>(sim_saturated) / static_cast<double>(sim_azimuths);
  INFO("sim-F2: " << 100.0 * sim_share << " % saturated azimuths");
  CHECK(std::abs(sim_share - share) <= 0.05);
#endif
}

// What the calibrated profiles reach (docs/simulator.md): sim-F2 tracks the real
// newer-firmware scan, which itself misses Table I for K-strongest (+53 %) and BFAR (+29 %);
// sim-F1 has no real scan to calibrate against and is calibrated to Table I through the
// sensor statistics (floor level, target strength and spread, range lobe and range law, the
// noise's range correlation for F2); K-strongest, CFEAR and MSCA stay 18-29 % high and Cen 2018
// 39 % low. The bounds hold today's state (F2 11 of 13 within 15 %, BFAR in since sim-F2's
// close-set suburbs, none beyond 65 %; F1 9 of 13, none beyond 45 %) so that a regression
// fails; tighten them as the model improves.
#ifdef NDEBUG  // Release only: 13 extractors on 8 full scans per firmware
TEST_CASE("sim point counts: sim-F2 paper presets against Table I") {
  const auto s = survey("sim-F2", cfar::dataset::f2, 2);
  check_against_table_i(
      s, 0.65,
      {"ca", "cago", "caso", "is", "vi", "os", "tm", "msca", "bfar", "cen2018", "cen2019"});
}
TEST_CASE("sim point counts: sim-F1 paper presets against Table I") {
  const auto s = survey("sim-F1", cfar::dataset::f1, 2);
  check_against_table_i(s, 0.45, {"ca", "cago", "caso", "is", "vi", "os", "tm", "bfar", "cen2019"});
}
#endif
