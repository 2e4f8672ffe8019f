// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include <doctest/doctest.h>

#include <radar_extract/io/boreas_poses.hpp>
#include <radar_extract/se2.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
using radar_extract::input_error;

namespace {

// pyboreas' frame-rotation matrices written out element by element (the reference).
Eigen::Matrix3d py_roll(double r) {
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, std::cos(r), std::sin(r), 0, -std::sin(r), std::cos(r);
  return m;
}
Eigen::Matrix3d py_pitch(double p) {
  Eigen::Matrix3d m;
  m << std::cos(p), 0, -std::sin(p), 0, 1, 0, std::sin(p), 0, std::cos(p);
  return m;
}
Eigen::Matrix3d py_yaw(double y) {
  Eigen::Matrix3d m;
  m << std::cos(y), std::sin(y), 0, -std::sin(y), std::cos(y), 0, 0, 0, 1;
  return m;
}

const char* const header =
    "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,angvel_z,"
    "angvel_y,angvel_x\n";

}  // namespace

TEST_CASE("boreas_poses: the rotation is pyboreas' roll(r) @ pitch(p) @ yaw(h)") {
  io::boreas_pose_record r;
  r.easting = 10;
  r.northing = 20;
  r.altitude = 3;
  r.roll = 3.1;
  r.pitch = 0.02;
  r.heading = 0.7;
  const Eigen::Matrix3d expected = py_roll(r.roll) * py_pitch(r.pitch) * py_yaw(r.heading);
  CHECK((r.pose().linear() - expected).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(r.pose().translation().isApprox(Eigen::Vector3d(10, 20, 3)));
  // The planar version: z = 0, roll -> pi, pitch -> 0; the SE(2) heading is the heading.
  const auto planar = r.planar_pose();
  CHECK(planar.translation().z() == 0.0);
  const Eigen::Matrix3d flat = py_roll(std::numbers::pi) * py_yaw(r.heading);
  CHECK((planar.linear() - flat).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(radar_extract::se2::from_se3(planar).theta == doctest::Approx(0.7));
  // Record from pose inverts pose().
  const auto back = io::boreas_record_from_pose({5, r.pose()});
  CHECK(back.roll == doctest::Approx(3.1));
  CHECK(back.pitch == doctest::Approx(0.02));
  CHECK(back.heading == doctest::Approx(0.7));
  CHECK(back.pose().isApprox(r.pose(), 1e-12));
}

TEST_CASE("boreas_poses: GPSTime unit is detected by digit count and round trips") {
  std::istringstream ns(std::string(header) +
                        "1628184886551599081,1,2,3,4,5,6,3.1,0.01,0.2,0.001,0.002,0.003\n");
  const auto a = io::read_boreas_poses(ns, "ns.csv");
  REQUIRE(a.size() == 1);
  CHECK(a[0].unit == io::gps_time_unit::nanoseconds);
  CHECK(a[0].timestamp_us() == 1628184886551599);
  CHECK(a[0].angvel_x == 0.003);
  std::istringstream us(std::string(header) + "1630597331060160,1,2,3,4,5,6,7,8,9,10,11,12\n\n");
  const auto b = io::read_boreas_poses(us, "us.csv");
  REQUIRE(b.size() == 1);
  CHECK(b[0].unit == io::gps_time_unit::microseconds);
  CHECK(b[0].timestamp_us() == 1630597331060160);
  CHECK(b[0].heading == 9.0);
  std::vector<io::boreas_pose_record> both{a[0], b[0]};
  both[1].unit = io::gps_time_unit::nanoseconds;  // the writer keeps each record's value
  both[1].gps_time = 1630597331060160123;
  std::stringstream s;
  io::write_boreas_poses(s, both);
  CHECK(io::read_boreas_poses(s, "rt.csv") == both);
}

TEST_CASE("boreas_poses: leading zeros do not change the detected unit") {
  std::istringstream in("0001630597331060160,1,2,3,4,5,6,7,8,9,10,11,12\n");
  const auto r = io::read_boreas_poses(in, "z.csv");
  CHECK(r.at(0).unit == io::gps_time_unit::microseconds);
  std::stringstream s;
  io::write_boreas_poses(s, r);
  CHECK(io::read_boreas_poses(s, "z2.csv") == r);
}

TEST_CASE("boreas_poses: headerless files and extra columns") {
  std::istringstream plain("1630597331060160,1,2,3,4,5,6,7,8,9,10,11,12\n");
  CHECK(io::read_boreas_poses(plain, "p.csv").at(0).angvel_x == 12.0);
  std::istringstream extra(
      "latitude,GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,"
      "angvel_z,angvel_y,angvel_x\n43.7,1630597331060160,1,2,3,4,5,6,7,8,9,10,11,12\n");
  const auto e = io::read_boreas_poses(extra, "e.csv");
  CHECK(e.at(0).easting == 1.0);
  CHECK(e.at(0).gps_time == 1630597331060160);
}

TEST_CASE("boreas_poses: bad rows name the file, line and field") {
  const auto bad = [](const std::string& body) {
    std::istringstream in(std::string(header) + body);
    return io::read_boreas_poses(in, "bad.csv");
  };
  CHECK_THROWS_WITH_AS(bad("1630597331060160,1,2,3,4,5,6,7,8,9,10,11\n"),
                       doctest::Contains("bad.csv:2: expected 13 fields, found 12"), input_error);
  CHECK_THROWS_WITH_AS(bad("1630597331060160,1,2,3,x4,5,6,7,8,9,10,11,12\n"),
                       doctest::Contains("bad.csv:2: field 'vel_east' is not a finite number"),
                       input_error);
  CHECK_THROWS_WITH_AS(bad("1630597331060160,1,2,3,4,5,6,7,8,9,10,,12\n"),
                       doctest::Contains("field 'angvel_y' is missing"), input_error);
  CHECK_THROWS_WITH_AS(bad("1630597331060160,1,2,3,4,5,6,nan,8,9,10,11,12\n"),
                       doctest::Contains("'roll'"), input_error);
  CHECK_THROWS_WITH_AS(bad("16305973310.5,1,2,3,4,5,6,7,8,9,10,11,12\n"),
                       doctest::Contains("'GPSTime' is not an integer"), input_error);
  CHECK_THROWS_WITH_AS(bad("1630597331060160,1,2,3,4,5,6,7,8,9,10,11,12\n"
                           "1630597331060160000,1,2,3,4,5,6,7,8,9,10,11,12\n"),
                       doctest::Contains("bad.csv:3"), input_error);
  std::istringstream no_col("GPSTime,easting\n");
  CHECK_THROWS_WITH_AS((void)io::read_boreas_poses(no_col, "h.csv"), doctest::Contains("northing"),
                       input_error);
  CHECK_THROWS_WITH_AS(
      (void)io::read_boreas_poses(std::filesystem::path("/nonexistent/radar_poses.csv")),
      doctest::Contains("file not found"), input_error);
}

TEST_CASE("boreas_poses: the pyboreas demo files load in both units") {
  const auto dir = radar_extract::test::data_dir("pyboreas_demo");
  if (!dir) return;
  const auto a =
      io::read_boreas_poses(*dir / "gt/boreas-2021-08-05-13-34/applanix/radar_poses.csv");
  const auto b =
      io::read_boreas_poses(*dir / "gt/boreas-2021-09-02-11-42/applanix/radar_poses.csv");
  REQUIRE(a.size() == 4477);
  REQUIRE(b.size() == 4134);
  CHECK(a[0].unit == io::gps_time_unit::nanoseconds);
  CHECK(a[0].timestamp_us() == 1628184886551599);
  CHECK(b[0].unit == io::gps_time_unit::microseconds);
  CHECK(b[0].timestamp_us() == 1630597331060160);
  for (const auto* seq : {&a, &b}) {
    bool increasing = true;
    bool z_down = true;
    for (std::size_t i = 0; i < seq->size(); ++i) {
      if (i > 0) increasing = increasing && (*seq)[i].gps_time > (*seq)[i - 1].gps_time;
      z_down = z_down && (*seq)[i].pose()(2, 2) < -0.9;  // radar frame z points down
    }
    CHECK(increasing);
    CHECK(z_down);
    // Radar at 4 Hz: about 250 ms between rows.
    const auto dt = (*seq)[1].timestamp_us() - (*seq)[0].timestamp_us();
    CHECK(dt > 240000);
    CHECK(dt < 260000);
  }
}
