// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/io/oxford_odometry.hpp>
#include <radar_extract/se2.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
using radar_extract::input_error;

namespace {

const char* const header =
    "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,"
    "destination_radar_timestamp\n";

std::vector<std::int64_t> oxford_scan_times(const std::filesystem::path& dir) {
  std::ifstream in(dir / "radar.timestamps");
  std::vector<std::int64_t> t;
  std::int64_t v = 0;
  int valid = 0;
  while (in >> v >> valid) t.push_back(v);
  return t;
}

}  // namespace

TEST_CASE("oxford_odometry: relative() is Rz(yaw) Ry(pitch) Rx(roll) with the translation") {
  io::oxford_odometry_record r;
  r.x = 1;
  r.y = 2;
  r.z = 3;
  r.roll = 0.1;
  r.pitch = -0.2;
  r.yaw = 0.3;
  const double cr = std::cos(0.1), sr = std::sin(0.1), cp = std::cos(-0.2), sp = std::sin(-0.2),
               cy = std::cos(0.3), sy = std::sin(0.3);
  Eigen::Matrix3d rz, ry, rx;
  rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  CHECK((r.relative().linear() - rz * ry * rx).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(r.relative().translation() == Eigen::Vector3d(1, 2, 3));
}

TEST_CASE("oxford_odometry: chaining, joining on radar timestamps, round trip") {
  std::vector<io::oxford_odometry_record> recs(2);
  recs[0] = {11, 10, 1.0, 0.0, 0.0, 0.0, 0.0, 0.5, 200, 100};
  recs[1] = {12, 11, 2.0, 0.5, 0.0, 0.0, 0.0, -0.25, 300, 200};
  const std::vector<std::int64_t> times{100, 200, 300};
  const auto traj = io::chain_oxford_odometry(recs, times);
  REQUIRE(traj.size() == 3);
  CHECK(traj[0].pose.isApprox(Eigen::Isometry3d::Identity()));
  const auto expected = radar_extract::se2{1.0, 0.0, 0.5} * radar_extract::se2{2.0, 0.5, -0.25};
  const auto got = traj[2].planar();
  CHECK(got.x == doctest::Approx(expected.x));
  CHECK(got.y == doctest::Approx(expected.y));
  CHECK(got.theta == doctest::Approx(0.25));
  CHECK(traj[2].timestamp_us == 300);
  const std::vector<std::int64_t> gap{100, 300};
  CHECK_THROWS_WITH_AS((void)io::chain_oxford_odometry(recs, gap, "gt.csv"),
                       doctest::Contains("gt.csv: no ground-truth row from scan 100 to scan 300"),
                       input_error);
  std::stringstream s;
  io::write_oxford_odometry(s, recs);
  CHECK(io::read_oxford_odometry(s, "rt.csv") == recs);
}

TEST_CASE("oxford_odometry: bad rows name the file, line and field") {
  const auto bad = [](const std::string& body) {
    std::istringstream in(std::string(header) + body);
    return io::read_oxford_odometry(in, "gt.csv");
  };
  CHECK_THROWS_WITH_AS(bad("1,2,0.1,0.2,0,0,0,0.01,3\n"),
                       doctest::Contains("gt.csv:2: expected 10 fields, found 9"), input_error);
  CHECK_THROWS_WITH_AS(bad("1,2,0.1,0.2,0,0,0,0.01,3,4\n1,2,0.1,abc,0,0,0,0.01,3,4\n"),
                       doctest::Contains("gt.csv:3: field 'y' is not a finite number: 'abc'"),
                       input_error);
  CHECK_THROWS_WITH_AS(bad("1,2,0.1,0.2,0,0,0,0.01,3.5,4\n"),
                       doctest::Contains("'source_radar_timestamp' is not an integer"),
                       input_error);
  std::istringstream empty;
  CHECK_THROWS_AS((void)io::read_oxford_odometry(empty, "e.csv"), input_error);
  std::istringstream wrong("a,b,c\n");
  CHECK_THROWS_WITH_AS((void)io::read_oxford_odometry(wrong, "w.csv"),
                       doctest::Contains("no column 'source_timestamp'"), input_error);
}

TEST_CASE("oxford_odometry: the real ground truth gives 10 transforms for the 11 tiny scans") {
  const auto dir = radar_extract::test::data_dir("oxford_tiny");
  if (!dir) return;
  const auto recs = io::read_oxford_odometry(*dir / "gt" / "radar_odometry.csv");
  CHECK(recs.size() > 1000);
  const auto times = oxford_scan_times(*dir);
  REQUIRE(times.size() == 11);
  const auto rel = io::oxford_relative_poses(recs, times);
  REQUIRE(rel.size() == 10);
  // README example: 1547131046606586 <- 1547131046353776.
  REQUIRE(times[0] == 1547131046353776);
  REQUIRE(times[1] == 1547131046606586);
  const auto first = radar_extract::se2::from_se3(rel[0]);
  CHECK(first.x == doctest::Approx(2.40255).epsilon(1e-9));
  CHECK(first.y == doctest::Approx(-0.022744).epsilon(1e-9));
  CHECK(first.theta == doctest::Approx(-0.011546).epsilon(1e-9));
  // Each relative transform is a forward motion of a few metres (about 10 m/s at 4 Hz).
  for (const auto& t : rel) {
    CHECK(t.translation().x() > 1.0);
    CHECK(t.translation().x() < 5.0);
  }
  const auto traj = io::chain_oxford_odometry(recs, times);
  REQUIRE(traj.size() == 11);
  for (std::size_t k = 1; k < traj.size(); ++k) {
    CHECK(traj[k].timestamp_us == times[k]);
    const Eigen::Isometry3d step = traj[k - 1].pose.inverse() * traj[k].pose;
    CHECK(step.isApprox(rel[k - 1], 1e-9));
  }
}
