// SPDX-License-Identifier: BSD-3-Clause
// Target 1 of the simulator calibration (docs/simulator.md): with the paper presets, the
// 13 extractors' mean points per scan on sim-F1 and sim-F2 against Table I's "Avg # Points".
#include <cmath>
#include <string>

#include <doctest/doctest.h>

#include <radar_extract/sim/dataset.hpp>
#include <radar_extract/sim/point_count_survey.hpp>

using namespace radar_extract;

namespace {

#ifdef NDEBUG  // the surveys run in Release only (see below)
/// A few scans of every testing sequence (the full study uses all of them).
sim::point_count_survey survey(const std::string& name, cfar::dataset firmware,
                               std::size_t per_sequence) {
  sim::point_count_survey s(firmware);
  sim::simulated_scan scan;
  for (auto spec : sim::dataset(name).of(sim::split::testing)) {
    spec.drive.length_m = std::min(spec.drive.length_m, 300.0);
    sim::sequence seq(spec);
    for (std::size_t k = 0; k < per_sequence; ++k) {
      seq.render(10 + k * (seq.size() - 11) / per_sequence, scan);
      s.add(scan.scan.view());
    }
  }
  return s;
}

void check_against_table_i(const sim::point_count_survey& s, double tolerance,
                           std::size_t required_within_15) {
  for (std::size_t k = 0; k < sim::paper_point_counts.size(); ++k) {
    INFO(sim::paper_point_counts[k].extractor
         << ": " << s.mean(k) << " points per scan, Table I "
         << sim::paper_points(sim::paper_point_counts[k].extractor, s.firmware()));
    CHECK(std::abs(s.relative_error(k)) <= tolerance);
  }
  CHECK(s.within(0.15) >= required_within_15);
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

// What the calibrated profiles reach (docs/simulator.md): sim-F2 tracks the real
// newer-firmware scan, which itself misses Table I for K-strongest (+53 %) and BFAR (+29 %);
// sim-F1 has no real scan to calibrate against and is still far from Table I for most CFAR
// variants. The bounds hold today's state so that a regression fails; tighten them as the
// model improves.
#ifdef NDEBUG  // Release only: 13 extractors on 8 full scans per firmware
constexpr double point_tolerance_f2 = 0.70;
constexpr std::size_t point_within_f2 = 4;
constexpr double point_tolerance_f1 = 1.70;
constexpr std::size_t point_within_f1 = 2;

TEST_CASE("sim point counts: sim-F2 paper presets against Table I") {
  const auto s = survey("sim-F2", cfar::dataset::f2, 2);
  check_against_table_i(s, point_tolerance_f2, point_within_f2);
}
TEST_CASE("sim point counts: sim-F1 paper presets against Table I") {
  const auto s = survey("sim-F1", cfar::dataset::f1, 2);
  check_against_table_i(s, point_tolerance_f1, point_within_f1);
}
#endif
