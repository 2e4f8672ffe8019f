// SPDX-License-Identifier: BSD-3-Clause
#include <sstream>
#include <string>

#include <doctest/doctest.h>

#include <radar_extract/io/tum_poses.hpp>

namespace io = radar_extract::io;
using radar_extract::input_error;

TEST_CASE("tum_poses: write then read keeps exact microseconds and the poses") {
  radar_extract::trajectory traj;
  for (int k = 0; k < 4; ++k) {
    radar_extract::stamped_pose p;
    p.timestamp_us = 1547131046353776 + k * 250001 - (k == 3 ? 3000000000000000 : 0);
    p.pose.linear() =
        Eigen::AngleAxisd(2.0 * k + 0.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    p.pose.translation() = Eigen::Vector3d(k, -k * 0.5, 7.25);
    traj.push_back(p);
  }
  traj[3].timestamp_us = -1500001;  // negative times survive too
  std::stringstream s;
  io::write_tum_poses(s, traj);
  CHECK(s.str().rfind("1547131046.353776 ", 0) == 0);
  const auto back = io::read_tum_poses(s, "rt.txt");
  REQUIRE(back.size() == traj.size());
  for (std::size_t k = 0; k < traj.size(); ++k) {
    CHECK(back[k].timestamp_us == traj[k].timestamp_us);
    CHECK(back[k].pose.isApprox(traj[k].pose, 1e-14));
  }
}

TEST_CASE("tum_poses: comments, short fractions and exponents") {
  std::istringstream in(
      "# timestamp x y z qx qy qz qw\n\n1.5 1 2 3 0 0 0 2\n  2 0 0 0 0 0 1 0\n1e-3 0 0 0 0 0 0 "
      "1\n");
  const auto t = io::read_tum_poses(in, "t.txt");
  REQUIRE(t.size() == 3);
  CHECK(t[0].timestamp_us == 1500000);
  CHECK(t[0].pose.linear().isApprox(Eigen::Matrix3d::Identity()));  // normalised quaternion
  CHECK(t[1].timestamp_us == 2000000);
  CHECK(t[1].pose.linear()(0, 0) == doctest::Approx(-1.0));
  CHECK(t[2].timestamp_us == 1000);
}

TEST_CASE("tum_poses: bad lines name the file, line and field") {
  std::istringstream few("1.0 1 2 3 0 0 0\n");
  CHECK_THROWS_WITH_AS((void)io::read_tum_poses(few, "t.txt"),
                       doctest::Contains("t.txt:1: expected 8 fields, found 7"), input_error);
  std::istringstream word("# c\n1.0 1 2 3 0 0 q 1\n");
  CHECK_THROWS_WITH_AS((void)io::read_tum_poses(word, "t.txt"),
                       doctest::Contains("t.txt:2: field 'qz' is not a finite number"),
                       input_error);
  std::istringstream stamp("1.x 1 2 3 0 0 0 1\n");
  CHECK_THROWS_WITH_AS((void)io::read_tum_poses(stamp, "t.txt"), doctest::Contains("'timestamp'"),
                       input_error);
  std::istringstream zero("1.0 1 2 3 0 0 0 0\n");
  CHECK_THROWS_WITH_AS((void)io::read_tum_poses(zero, "t.txt"), doctest::Contains("quaternion"),
                       input_error);
}
