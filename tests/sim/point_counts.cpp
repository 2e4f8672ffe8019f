// SPDX-License-Identifier: BSD-3-Clause
// Target 1 of the simulator calibration (docs/simulator.md): with the paper presets, the
// 13 extractors' mean points per scan on sim-F1 and sim-F2 against Table I's "Avg # Points".
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/sim/dataset.hpp>
#include <radar_extract/sim/point_count_survey.hpp>

using namespace radar_extract;

namespace {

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

// What the calibrated profiles reach (docs/simulator.md): sim-F2 tracks the real
// newer-firmware scan, which itself misses Table I for K-strongest (+53 %) and BFAR (+29 %);
// sim-F1 has no real scan to calibrate against and is calibrated to Table I through the
// sensor statistics (floor level, target strength and spread, range lobe and range law, the
// noise's range correlation for F2); K-strongest, CFEAR and MSCA stay 18-29 % high and Cen 2018
// 39 % low. The bounds hold today's state (F2 10 of 13 within 15 %, none beyond 65 %; F1 9 of
// 13, none beyond 45 %) so that a regression fails; tighten them as the model improves.
#ifdef NDEBUG  // Release only: 13 extractors on 8 full scans per firmware
TEST_CASE("sim point counts: sim-F2 paper presets against Table I") {
  const auto s = survey("sim-F2", cfar::dataset::f2, 2);
  check_against_table_i(
      s, 0.65, {"ca", "cago", "caso", "is", "vi", "os", "tm", "msca", "cen2018", "cen2019"});
}
TEST_CASE("sim point counts: sim-F1 paper presets against Table I") {
  const auto s = survey("sim-F1", cfar::dataset::f1, 2);
  check_against_table_i(s, 0.45, {"ca", "cago", "caso", "is", "vi", "os", "tm", "bfar", "cen2019"});
}
#endif
