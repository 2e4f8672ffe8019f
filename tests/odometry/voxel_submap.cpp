// SPDX-License-Identifier: BSD-3-Clause
#include <random>

#include <doctest/doctest.h>

#include <radar_extract/odometry/voxel_submap.hpp>

using radar_extract::odometry::voxel_submap;

namespace {

// Plain reference: brute force over every map point.
std::optional<double> brute_nearest_sq(const std::vector<Eigen::Vector2d>& pts,
                                       const Eigen::Vector2d& q, double gate) {
  std::optional<double> best;
  for (const auto& p : pts) {
    const double d = (p - q).squaredNorm();
    if (d <= gate * gate && (!best || d < *best)) best = d;
  }
  return best;
}

}  // namespace

TEST_CASE("voxel_submap: ring search equals brute force within the gate") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  for (double voxel : {0.5, 1.0, 2.5}) {
    voxel_submap map(voxel, 3);
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 600; ++i) pts.emplace_back(u(rng), u(rng));
    map.insert(pts);
    const auto stored = map.points();
    CHECK(stored.size() <= pts.size());
    CHECK(stored.size() > 100);
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector2d q(u(rng), u(rng));
      for (double gate : {0.7, 3.0, 6.0}) {
        const auto got = map.nearest(q, gate);
        const auto ref = brute_nearest_sq(stored, q, gate);
        REQUIRE(got.has_value() == ref.has_value());
        if (got) CHECK(got->distance_sq == doctest::Approx(*ref));
      }
    }
  }
}

TEST_CASE("voxel_submap: one point per voxel, floor keys, life times") {
  voxel_submap map(1.0, 3);
  map.insert({{0.2, 0.2}, {0.7, 0.9}, {-0.2, 0.2}});  // (-0.2) is another voxel than (0.2)
  CHECK(map.size() == 2);
  map.age();  // life 2
  map.insert({{10.5, 0.5}});
  map.age();  // first two: 1, new one: 2
  CHECK(map.size() == 3);
  map.insert({{0.3, 0.3}});  // refreshes the voxel at the origin, keeps its first point
  map.age();
  CHECK(map.size() == 2);
  const auto nb = map.nearest({0.3, 0.3}, 1.0);
  REQUIRE(nb.has_value());
  CHECK(nb->point.x() == doctest::Approx(0.2));
  map.age();
  map.age();
  CHECK(map.empty());
  CHECK_THROWS_AS(voxel_submap(0.0, 3), radar_extract::input_error);
  CHECK_THROWS_AS(voxel_submap(1.0, 0), radar_extract::input_error);
}

TEST_CASE("voxel_submap: local normal of a line") {
  voxel_submap map(1.0, 3);
  std::vector<Eigen::Vector2d> wall;
  for (int i = -20; i <= 20; ++i) wall.emplace_back(0.5 * i, 3.0);
  map.insert(wall);
  const auto n = map.local_normal({1.0, 3.0});
  REQUIRE(n.has_value());
  CHECK(std::abs(n->y()) == doctest::Approx(1.0));
  CHECK_FALSE(map.local_normal({30.0, 30.0}).has_value());
}

TEST_CASE("voxel_submap: several points per voxel, spacing, per-point life times") {
  voxel_submap map(1.0, 2, 3, 0.3);
  CHECK(map.max_points_per_voxel() == 3);
  // Four points in one voxel: the second is too close to the first, the fifth finds it full.
  map.insert({{0.1, 0.1}, {0.2, 0.1}, {0.9, 0.1}, {0.1, 0.9}, {0.9, 0.9}});
  CHECK(map.size() == 3);
  CHECK(map.voxel_count() == 1);
  const auto pts = map.points();
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = i + 1; j < pts.size(); ++j) CHECK((pts[i] - pts[j]).norm() >= 0.3);
  map.age();                   // every point: life 1
  map.insert({{0.85, 0.15}});  // refreshes (0.9, 0.1) only
  map.age();
  REQUIRE(map.size() == 1);
  CHECK(map.points()[0].x() == doctest::Approx(0.9));
  map.age();
  CHECK(map.empty());
  CHECK(map.voxel_count() == 0);
  CHECK_THROWS_AS(voxel_submap(1.0, 3, 0), radar_extract::input_error);
  CHECK_THROWS_AS(voxel_submap(1.0, 3, 2, -0.1), radar_extract::input_error);
}

TEST_CASE("voxel_submap: ring search equals brute force with several points per voxel") {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  voxel_submap map(1.0, 3, 5, 0.2);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 3000; ++i) pts.emplace_back(u(rng), u(rng));
  map.insert(pts);
  const auto stored = map.points();
  CHECK(stored.size() == map.size());
  CHECK(stored.size() > map.voxel_count());
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector2d q(u(rng), u(rng));
    for (double gate : {0.3, 2.0}) {
      const auto got = map.nearest(q, gate);
      const auto ref = brute_nearest_sq(stored, q, gate);
      REQUIRE(got.has_value() == ref.has_value());
      if (got) CHECK(got->distance_sq == doctest::Approx(*ref));
    }
  }
}

TEST_CASE("voxel_submap: map point rules on hand-made inserts") {
  using radar_extract::odometry::map_point_rule;
  // Three inserts into voxel (2, -1) of a 1 m map (centre (2.5, -0.5)), in three scans.
  const std::vector<Eigen::Vector2d> in = {
      {2.1, -0.9}, {2.6, -0.4}, {2.95, -0.05}};  // the second is the nearest the centre
  auto run = [&](map_point_rule rule, int life) {
    voxel_submap map(1.0, life, 1, 0.0, rule);
    CHECK(map.rule() == rule);
    for (std::size_t i = 0; i < in.size(); ++i) {
      if (i > 0) map.age();
      map.insert({in[i]});
    }
    REQUIRE(map.size() == 1);
    return map.points().front();
  };
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : in) mean += p;
  mean /= static_cast<double>(in.size());

  CHECK((run(map_point_rule::first, 3) - in.front()).norm() == doctest::Approx(0.0));
  CHECK((run(map_point_rule::centroid, 3) - mean).norm() == doctest::Approx(0.0).epsilon(1e-12));
  // The centroid is over the point's whole life: a life time of 2, refreshed every scan, does
  // not forget the first insert (the window centroid below does).
  CHECK((run(map_point_rule::centroid, 2) - mean).norm() == doctest::Approx(0.0).epsilon(1e-12));
  CHECK((run(map_point_rule::window_centroid, 3) - mean).norm() ==
        doctest::Approx(0.0).epsilon(1e-12));
  // Window of 2 scans: only the last two inserts count.
  const Eigen::Vector2d last_two = 0.5 * (in[1] + in[2]);
  CHECK((run(map_point_rule::window_centroid, 2) - last_two).norm() ==
        doctest::Approx(0.0).epsilon(1e-12));
  CHECK((run(map_point_rule::window_centroid, 1) - in.back()).norm() ==
        doctest::Approx(0.0).epsilon(1e-12));
  // Nearest the centre, whatever the order of the inserts.
  for (int life : {2, 3}) {
    CHECK((run(map_point_rule::closest_to_centre, life) - in[1]).norm() == doctest::Approx(0.0));
    voxel_submap rev(1.0, life, 1, 0.0, map_point_rule::closest_to_centre);
    rev.insert({in[2], in[0]});
    rev.age();
    rev.insert({in[1]});
    CHECK((rev.points().front() - in[1]).norm() == doctest::Approx(0.0));
  }
  // Negative voxel indices: centre of voxel (-3, -1) is (-2.5, -0.5).
  voxel_submap neg(1.0, 3, 1, 0.0, map_point_rule::closest_to_centre);
  neg.insert(
      {Eigen::Vector2d(-2.9, -0.1), Eigen::Vector2d(-2.45, -0.6), Eigen::Vector2d(-2.1, -0.9)});
  CHECK((neg.points().front() - Eigen::Vector2d(-2.45, -0.6)).norm() == doctest::Approx(0.0));
}

TEST_CASE("voxel_submap: window centroid against a plain per-scan reference") {
  using radar_extract::odometry::map_point_rule;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int life : {1, 2, 3, 5}) {
    voxel_submap win(1.0, life, 1, 0.0, map_point_rule::window_centroid);
    voxel_submap all(1.0, life, 1, 0.0, map_point_rule::centroid);
    std::vector<std::vector<Eigen::Vector2d>> scans;
    for (int s = 0; s < 12; ++s) {
      if (s > 0) {
        win.age();
        all.age();
      }
      std::vector<Eigen::Vector2d> scan;
      const int n = static_cast<int>(u(rng) * 4.0) + (s % 4 == 3 ? 0 : 1);  // some scans miss
      for (int i = 0; i < n; ++i) scan.emplace_back(5.0 + u(rng), 7.0 + u(rng));
      win.insert(scan);
      all.insert(scan);
      scans.push_back(scan);
      // Reference: mean of the last `life` scans' points, as long as the voxel lives.
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      int count = 0, since_hit = -1;
      for (int k = s; k >= 0 && k > s - life; --k)
        for (const auto& p : scans[static_cast<std::size_t>(k)]) {
          sum += p;
          ++count;
        }
      for (int k = s; k >= 0; --k)
        if (!scans[static_cast<std::size_t>(k)].empty()) {
          since_hit = s - k;
          break;
        }
      const bool alive = since_hit >= 0 && since_hit < life;
      REQUIRE(win.size() == (alive ? 1U : 0U));
      REQUIRE(all.size() == win.size());
      if (alive) {
        CHECK((win.points().front() - sum / count).norm() == doctest::Approx(0.0).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("voxel_submap: first-scan centroid is fixed after the creating scan") {
  using radar_extract::odometry::map_point_rule;
  voxel_submap map(1.0, 3, 1, 0.0, map_point_rule::first_scan_centroid);
  const Eigen::Vector2d a(0.1, 0.2), b(0.5, 0.8), c(0.9, 0.3), later(0.4, 0.4);
  map.insert({a, b});
  map.insert({c});  // same scan: still averaged
  const Eigen::Vector2d mean = (a + b + c) / 3.0;
  REQUIRE(map.size() == 1);
  CHECK((map.points().front() - mean).norm() == doctest::Approx(0.0).epsilon(1e-12));
  for (int s = 0; s < 5; ++s) {
    map.age();
    map.insert({later});  // refreshes the life, not the point
  }
  REQUIRE(map.size() == 1);
  CHECK((map.points().front() - mean).norm() == doctest::Approx(0.0).epsilon(1e-12));
}
