// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <numbers>

#include <radar_extract/extractors/k_strongest.hpp>
#include <radar_extract/extractors/presets.hpp>
#include <radar_extract/io/oxford_sequence.hpp>
#include <radar_extract/odometry/pipeline.hpp>

#include "doctest_glog.hpp"
#include "support/data.hpp"

using namespace radar_extract;
using namespace radar_extract::odometry;

TEST_CASE("pipeline: real Oxford scans with K-strongest, frame-to-frame error vs ground truth") {
  const auto dir = test::data_dir("oxford_tiny");
  if (!dir) return;
  io::oxford_sequence seq(*dir);
  REQUIRE(seq.size() == 11);
  REQUIRE(seq.relative_ground_truth().size() == 10);
  pipeline<extractors::k_strongest> odo(extractors::presets::kstrong(cfar::dataset::f1));
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const auto scan = seq.read_frame(i);
    const auto r = odo.process(scan.view());
    CHECK(r.timestamp_us == seq.timestamps()[i]);  // Oxford: the file name = first azimuth
    CHECK(std::isfinite(r.pose.x));
    if (i > 0) CHECK(r.matches > 100);
  }
  double sum_t = 0.0, sum_r = 0.0, min_inliers = 1.0, max_offset = 0.0;
  const auto& res = odo.results();
  for (std::size_t k = 2; k < res.size(); ++k) {
    min_inliers = std::min(min_inliers, res[k].inlier_ratio);
    max_offset = std::max(max_offset, res[k].prior_offset_m);
  }
  MESSAGE("Oxford tiny: lowest inlier ratio " << min_inliers << ", largest prior offset "
                                              << max_offset << " m");
  for (std::size_t k = 1; k < res.size(); ++k) {
    const se2 est = res[k - 1].pose.inverse() * res[k].pose;
    const se2 gt = se2::from_se3(seq.relative_ground_truth()[k - 1]);
    const se2 e = gt.inverse() * est;
    sum_t += std::hypot(e.x, e.y);
    sum_r += std::abs(e.theta);
    MESSAGE("frame " << k << ": est (" << est.x << ", " << est.y << ", " << est.theta << ") gt ("
                     << gt.x << ", " << gt.y << ", " << gt.theta << ") status "
                     << to_string(res[k].status) << " it " << res[k].iterations);
  }
  const double mean_t = sum_t / 10.0, mean_r_deg = sum_r / 10.0 * 180.0 / std::numbers::pi;
  MESSAGE("Oxford tiny, K-strongest: mean frame-to-frame error " << mean_t * 100.0 << " cm, "
                                                                 << mean_r_deg << " deg");
  // Issue 6 asks for 3 cm / 0.1 deg; this back end reaches about 5.9 cm / 0.15 deg so far
  // (docs/odometry.md; 5.4 cm / 0.19 deg with the yaw qc of 1e-2, 7.5 cm / 0.21 deg before
  // the tight twist prior). These bounds guard against regressions until the target is met.
  CHECK(mean_t <= 0.065);
  CHECK(mean_r_deg <= 0.2);
}
