// SPDX-License-Identifier: BSD-3-Clause
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/io/kitti_poses.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
using radar_extract::input_error;

TEST_CASE("kitti_poses: write then read gives the same poses exactly") {
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < 5; ++k) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(0.1 * k + 0.01, Eigen::Vector3d(0.3, -0.2, 1.0).normalized())
                     .toRotationMatrix();
    t.translation() = Eigen::Vector3d(1.0 / 3.0 * k, -2.5e5 * k, 1e-7);
    poses.push_back(t);
  }
  std::stringstream s;
  io::write_kitti_poses(s, poses);
  const auto back = io::read_kitti_poses(s, "rt.txt");
  REQUIRE(back.size() == poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) CHECK(back[k].matrix() == poses[k].matrix());
}

TEST_CASE("kitti_poses: bad lines name the file, line and field") {
  std::istringstream short_line("1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n");
  CHECK_THROWS_WITH_AS((void)io::read_kitti_poses(short_line, "k.txt"),
                       doctest::Contains("k.txt:2: expected 12 fields, found 11"), input_error);
  std::istringstream word("1 0 0 0 0 1 0 zero 0 0 1 0\n");
  CHECK_THROWS_WITH_AS((void)io::read_kitti_poses(word, "k.txt"),
                       doctest::Contains("k.txt:1: field 't1' is not a finite number"),
                       input_error);
  std::istringstream not_rot("2 0 0 0 0 1 0 0 0 0 1 0\n");
  CHECK_THROWS_WITH_AS((void)io::read_kitti_poses(not_rot, "k.txt"), doctest::Contains("rotation"),
                       input_error);
}

TEST_CASE("kitti_poses: the KITTI sequence 09 ground truth loads") {
  const auto dir = radar_extract::test::data_dir("kitti_reference");
  if (!dir) return;
  const auto poses = io::read_kitti_poses(*dir / "ground_truth/poses/09.txt");
  CHECK(poses.size() == 1591);
  CHECK(poses.front().isApprox(Eigen::Isometry3d::Identity(), 1e-6));
}
