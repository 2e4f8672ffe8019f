// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <string>

#include <doctest/doctest.h>

#include <radar_extract/eval/trajectory_plot.hpp>

#include "support/data.hpp"

namespace eval = radar_extract::eval;
using radar_extract::se2;
using radar_extract::stamped_pose;
using radar_extract::trajectory;

TEST_CASE("trajectory_plot: estimates are aligned to the ground truth's first pose") {
  trajectory gt, est;
  se2 g{50.0, -20.0, 0.5}, e{};
  for (int i = 0; i < 50; ++i) {
    gt.push_back(stamped_pose{i * 250000, g.to_se3()});
    est.push_back(stamped_pose{i * 250000, e.to_se3()});
    g = g * se2{2.0, 0.0, 0.03};
    e = e * se2{2.0, 0.0, 0.03};
  }
  const trajectory aligned = eval::align_to_first(gt, est);
  for (std::size_t i = 0; i < gt.size(); ++i)
    CHECK((aligned[i].pose.matrix() - gt[i].pose.matrix()).norm() < 1e-9);
  const auto plot = eval::trajectory_plot(gt, {{"kstrong", est}}, "sim-F2");
  REQUIRE(plot.series().size() == 2);
  CHECK(plot.series()[0].dash == "6 3");
  CHECK(plot.series()[1].x.back() == doctest::Approx(gt.back().pose.translation().x()));
  const std::string svg = plot.to_svg();
  CHECK(svg.find("kstrong") != std::string::npos);
  CHECK(svg.find("ground truth") != std::string::npos);
  plot.save(radar_extract::test::output_dir() / "trajectory_plot.svg");
}
