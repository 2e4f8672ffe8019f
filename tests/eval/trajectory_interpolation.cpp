// SPDX-License-Identifier: BSD-3-Clause
#include <cstdint>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/eval/trajectory_interpolation.hpp>

namespace eval = radar_extract::eval;
using radar_extract::se2;
using radar_extract::stamped_pose;
using radar_extract::trajectory;

TEST_CASE("trajectory_interpolation: exact at knots, constant velocity in between") {
  trajectory ref;
  for (int i = 0; i < 5; ++i)
    ref.push_back(stamped_pose{i * 100000, se2{2.0 * i, 1.0 * i, 0.1 * i}.to_se3()});
  const std::vector<std::int64_t> times{0, 100000, 150000, 375000, 400000};
  const auto out = eval::interpolate(ref, times);
  REQUIRE(out.size() == times.size());
  CHECK((out[1].pose.matrix() - ref[1].pose.matrix()).norm() == 0.0);
  CHECK(out[2].timestamp_us == 150000);
  CHECK(out[2].planar().x == doctest::Approx(3.0));
  CHECK(out[2].planar().y == doctest::Approx(1.5));
  CHECK(out[2].planar().theta == doctest::Approx(0.15));
  CHECK(out[3].planar().theta == doctest::Approx(0.375));
  CHECK((out[4].pose.matrix() - ref[4].pose.matrix()).norm() == 0.0);
}

TEST_CASE("trajectory_interpolation: no extrapolation, ordered input") {
  trajectory ref{stamped_pose{0, {}}, stamped_pose{10, {}}};
  const std::vector<std::int64_t> late{11};
  CHECK_THROWS_WITH_AS((void)eval::interpolate(ref, late), doctest::Contains("outside"),
                       radar_extract::input_error);
  trajectory unordered{stamped_pose{10, {}}, stamped_pose{10, {}}};
  const std::vector<std::int64_t> t{10};
  CHECK_THROWS_AS((void)eval::interpolate(unordered, t), radar_extract::input_error);
  CHECK_THROWS_AS((void)eval::interpolate(trajectory{}, t), radar_extract::input_error);
}
