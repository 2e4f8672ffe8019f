// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <limits>

#include <doctest/doctest.h>

#include <radar_extract/sim/detail/occluder_grid.hpp>
#include <radar_extract/sim/random.hpp>

namespace detail = radar_extract::sim::detail;

TEST_CASE("sim occluder_grid: ray casting equals brute force") {
  radar_extract::sim::random_stream r(8);
  std::vector<detail::occluder> items;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector2d a(r.uniform(-100, 100), r.uniform(-100, 100));
    if (i % 5 == 0) {
      items.push_back({a, a, r.uniform(0.1, 1.0)});
    } else {
      items.push_back({a, a + Eigen::Vector2d(r.uniform(-15, 15), r.uniform(-15, 15)), 0.0});
    }
  }
  const detail::occluder_grid grid(items, 4.0);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d o(r.uniform(-120, 120), r.uniform(-120, 120));
    const double ang = r.uniform(0, 6.283185307179586);
    const Eigen::Vector2d d(std::cos(ang), std::sin(ang));
    double brute = 150.0;
    for (const auto& s : items) brute = std::min(brute, detail::ray_hit(s, o, d));
    CHECK(grid.cast(o, d, 150.0) == doctest::Approx(brute).epsilon(1e-9));
  }
  const detail::occluder_grid empty;
  CHECK(empty.cast({0, 0}, {1, 0}, 42.0) == 42.0);
}

TEST_CASE("sim occluder_grid: segment and disc hits") {
  const detail::occluder seg{{5, -1}, {5, 1}, 0.0};
  CHECK(detail::ray_hit(seg, {0, 0}, {1, 0}) == doctest::Approx(5.0));
  CHECK(std::isinf(detail::ray_hit(seg, {0, 0}, {-1, 0})));
  const detail::occluder disc{{10, 0}, {10, 0}, 1.0};
  CHECK(detail::ray_hit(disc, {0, 0}, {1, 0}) == doctest::Approx(9.0));
  CHECK(std::isinf(detail::ray_hit(disc, {0, 2}, {1, 0})));
}
