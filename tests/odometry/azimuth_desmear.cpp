// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/odometry/ct_icp/azimuth_desmear.hpp>

using radar_extract::make_point;
using radar_extract::radar_point;
using radar_extract::odometry::detail::desmear_azimuth;

namespace {

constexpr double deg = std::numbers::pi / 180.0;
constexpr double row_step = 0.9 * deg;  // Oxford: 400 rows per turn

radar_point at_row(std::uint32_t row, double range_m, float intensity = 100.0F) {
  return make_point(range_m, row * row_step, 1000 * static_cast<std::int64_t>(row), row, intensity);
}

std::vector<radar_point> run(const std::vector<radar_point>& in, double tol, double span_deg) {
  std::vector<const radar_point*> ptrs;
  for (const auto& p : in) ptrs.push_back(&p);
  return desmear_azimuth(ptrs, tol, span_deg * deg);
}

}  // namespace

TEST_CASE("desmear_azimuth: a target smeared over rows becomes one point at its centre") {
  // Rows 10..12 at ranges 50.00, 50.08, 50.04 (range-bin jitter): one point at the mean
  // bearing (row 11) and the mean range, timed like the row nearest that bearing.
  const std::vector<radar_point> in = {at_row(10, 50.00), at_row(11, 50.08, 140.0F),
                                       at_row(12, 50.04)};
  const auto out = run(in, 0.5, 5.0);
  REQUIRE(out.size() == 1);
  const double bearing = std::atan2(out[0].y_m, out[0].x_m);
  CHECK(bearing == doctest::Approx(11.0 * row_step).epsilon(1e-12));
  CHECK(std::hypot(out[0].x_m, out[0].y_m) == doctest::Approx(50.04).epsilon(1e-12));
  CHECK(out[0].range_m == doctest::Approx(50.04).epsilon(1e-12));
  CHECK(out[0].azimuth_index == 11);
  CHECK(out[0].timestamp_us == 11000);
  CHECK(out[0].intensity == doctest::Approx(140.0));
}

TEST_CASE("desmear_azimuth: targets apart in range or in rows stay apart") {
  // Two targets in the same rows 5 m apart in range, a third after a gap of one empty row.
  const std::vector<radar_point> in = {at_row(20, 30.0), at_row(20, 35.0), at_row(21, 30.1),
                                       at_row(21, 35.1), at_row(23, 30.1)};
  const auto out = run(in, 0.5, 5.0);
  REQUIRE(out.size() == 3);
  std::vector<double> ranges;
  for (const auto& p : out) ranges.push_back(std::hypot(p.x_m, p.y_m));
  std::sort(ranges.begin(), ranges.end());
  CHECK(ranges[0] == doctest::Approx(30.05));
  CHECK(ranges[1] == doctest::Approx(30.1));
  CHECK(ranges[2] == doctest::Approx(35.05));
}

TEST_CASE("desmear_azimuth: a long arc is cut into pieces no wider than the span") {
  // A wall at 40 m over rows 0..19 (17.1 deg): pieces of at most 3 deg (rows 0-3, 4-7, ...),
  // every input represented by exactly one piece, pieces in row order.
  std::vector<radar_point> in;
  for (std::uint32_t r = 0; r < 20; ++r) in.push_back(at_row(r, 40.0));
  const auto out = run(in, 0.5, 3.0);
  REQUIRE(out.size() == 5);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double bearing = std::atan2(out[i].y_m, out[i].x_m);
    CHECK(bearing == doctest::Approx((4.0 * static_cast<double>(i) + 1.5) * row_step));
  }
}

TEST_CASE("desmear_azimuth: a bearing across +-pi and the sweep's wrap") {
  // Rows 199..201 straddle the bearing pi (200 * 0.9 deg = 180 deg): the mean is pi, not 0.
  const std::vector<radar_point> in = {at_row(199, 20.0), at_row(200, 20.0), at_row(201, 20.0),
                                       at_row(0, 20.0), at_row(399, 20.0)};
  const auto out = run(in, 0.5, 5.0);
  // Rows 399 and 0 are adjacent in bearing but a scan period apart in time: not joined.
  REQUIRE(out.size() == 3);
  CHECK(out[0].azimuth_index == 0);
  CHECK(out[1].azimuth_index == 200);
  CHECK(std::abs(std::atan2(out[1].y_m, out[1].x_m)) == doctest::Approx(std::numbers::pi));
  CHECK(out[2].azimuth_index == 399);
}

TEST_CASE("desmear_azimuth: no points, and a zero span keeps every row apart") {
  CHECK(run({}, 0.5, 3.0).empty());
  const std::vector<radar_point> in = {at_row(1, 10.0), at_row(2, 10.0), at_row(3, 10.0)};
  CHECK(run(in, 0.5, 0.0).size() == 3);
}
