// SPDX-License-Identifier: BSD-3-Clause
#include <sstream>
#include <string>

#include <doctest/doctest.h>

#include <radar_extract/io/boreas_benchmark_poses.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
using radar_extract::input_error;

TEST_CASE("boreas_benchmark_poses: write then read is exact") {
  radar_extract::trajectory traj;
  for (int k = 0; k < 3; ++k) {
    radar_extract::stamped_pose p;
    p.timestamp_us = 1630597331027681 + k * 100002;
    p.pose.linear() = Eigen::AngleAxisd(0.3 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    p.pose.translation() = Eigen::Vector3d(4508855.128129244 + k, -1888589.572904222, 0.1);
    traj.push_back(p);
  }
  std::stringstream s;
  io::write_boreas_benchmark_poses(s, traj);
  const auto back = io::read_boreas_benchmark_poses(s, "p.txt");
  REQUIRE(back.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(back[k].timestamp_us == traj[k].timestamp_us);
    CHECK(back[k].pose.matrix() == traj[k].pose.matrix());
  }
}

TEST_CASE("boreas_benchmark_poses: bad lines name the file, line and field") {
  std::istringstream few("1630597331027681 1 0 0 0 0 1 0 0 0 0 1\n");
  CHECK_THROWS_WITH_AS((void)io::read_boreas_benchmark_poses(few, "p.txt"),
                       doctest::Contains("p.txt:1: expected 13 fields, found 12"), input_error);
  std::istringstream stamp("16305973.5 1 0 0 0 0 1 0 0 0 0 1 0\n");
  CHECK_THROWS_WITH_AS((void)io::read_boreas_benchmark_poses(stamp, "p.txt"),
                       doctest::Contains("'timestamp_us' is not an integer"), input_error);
}

TEST_CASE("boreas_benchmark_poses: the pyboreas demo predictions load") {
  const auto dir = radar_extract::test::data_dir("pyboreas_demo");
  if (!dir) return;
  const auto pred = io::read_boreas_benchmark_poses(*dir / "pred/3d/boreas-2021-09-02-11-42.txt");
  REQUIRE(pred.size() > 100);
  CHECK(pred[0].timestamp_us == 1630597331027681);
  for (std::size_t k = 1; k < pred.size(); ++k)
    CHECK(pred[k].timestamp_us > pred[k - 1].timestamp_us);
}
