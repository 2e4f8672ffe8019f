// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <cstddef>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/eval/relative_pose_error.hpp>

namespace eval = radar_extract::eval;
using radar_extract::se2;
using radar_extract::stamped_pose;
using radar_extract::trajectory;

TEST_CASE("relative_pose_error: a known per-step error is recovered") {
  // Each estimated step is the true step followed by a 3 cm sideways and 0.1 deg error.
  const se2 step_error{0.0, 0.03, 0.1 * 3.141592653589793 / 180.0};
  std::vector<se2> gt(20), est(20);
  for (std::size_t i = 1; i < gt.size(); ++i) {
    const se2 step{2.0 + 0.1 * static_cast<double>(i), 0.0, 0.02};
    gt[i] = gt[i - 1] * step;
    est[i] = est[i - 1] * (step * step_error);
  }
  const auto r = eval::frame_to_frame_error(std::span<const se2>(gt), std::span<const se2>(est));
  REQUIRE(r.translation_m.size() == 19);
  CHECK(r.mean_translation_m == doctest::Approx(0.03));
  CHECK(r.mean_rotation_deg() == doctest::Approx(0.1));
  CHECK(r.rms_translation_m == doctest::Approx(0.03));
  CHECK(r.max_rotation_rad == doctest::Approx(step_error.theta));
  // the same from relative transforms given directly
  std::vector<se2> gd, ed;
  for (std::size_t i = 0; i + 1 < gt.size(); ++i) {
    gd.push_back(gt[i].inverse() * gt[i + 1]);
    ed.push_back(est[i].inverse() * est[i + 1]);
  }
  const auto d = eval::relative_transform_error(std::span<const se2>(gd), std::span<const se2>(ed));
  CHECK(d.mean_translation_m == doctest::Approx(r.mean_translation_m));
  // and in SE(3)
  trajectory g3, e3;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    g3.push_back(stamped_pose{static_cast<std::int64_t>(i), gt[i].to_se3()});
    e3.push_back(stamped_pose{static_cast<std::int64_t>(i), est[i].to_se3()});
  }
  const auto r3 = eval::frame_to_frame_error(g3, e3);
  CHECK(r3.mean_translation_m == doctest::Approx(0.03));
  CHECK(r3.mean_rotation_rad == doctest::Approx(step_error.theta));
}

TEST_CASE("relative_pose_error: global offsets do not matter; sizes must match") {
  std::vector<se2> gt(5), est(5);
  for (std::size_t i = 1; i < gt.size(); ++i) gt[i] = gt[i - 1] * se2{1.0, 0.0, 0.1};
  const se2 offset{10, 5, 1.0};
  for (std::size_t i = 0; i < gt.size(); ++i) est[i] = offset * gt[i];
  const auto r = eval::frame_to_frame_error(std::span<const se2>(gt), std::span<const se2>(est));
  CHECK(r.max_translation_m < 1e-12);
  CHECK(r.max_rotation_rad < 1e-12);
  std::vector<se2> shorter(4);
  CHECK_THROWS_AS(
      (void)eval::frame_to_frame_error(std::span<const se2>(gt), std::span<const se2>(shorter)),
      radar_extract::input_error);
  const auto empty = eval::frame_to_frame_error(std::span<const se2>(), std::span<const se2>());
  CHECK(empty.mean_translation_m == 0.0);
}
