// SPDX-License-Identifier: BSD-3-Clause
// Registration of one scan (~1000 points) against its sub-map, and the nearest-neighbour
// association by the voxel ring search vs brute force (the reference) in the same run.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include <radar_extract/odometry/ct_icp.hpp>

namespace odo = radar_extract::odometry;

namespace {

std::vector<Eigen::Vector2d> world_points() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-80.0, 80.0);
  std::vector<Eigen::Vector2d> w;
  for (int i = 0; i < 1300; ++i) w.emplace_back(u(rng), u(rng));
  return w;
}

// ~1000 points of `world` seen by a sensor moving at 10 m/s over one 0.25 s revolution.
radar_extract::point_cloud scan_of(const std::vector<Eigen::Vector2d>& world) {
  radar_extract::point_cloud c;
  c.scan_timestamp_us = 125'000;
  const odo::vec3<double> v(10.0, 0.0, 0.1);
  for (const auto& p : world) {
    double b = std::atan2(p.y(), p.x());
    if (b < 0) b += 2 * std::numbers::pi;
    const auto a = static_cast<std::int64_t>(b / (2 * std::numbers::pi) * 400);
    const std::int64_t t = (a + 1) * 625;
    const auto pose = odo::cv_extrapolate_pose<double>(odo::vec3<double>::Zero(), v,
                                                       1e-6 * static_cast<double>(t));
    const auto s = odo::se2_apply<double>(odo::se2_inverse<double>(pose), p.x(), p.y());
    if (s.norm() < 2.0 || s.norm() > 80.0) continue;
    radar_extract::radar_point q;
    q.x_m = s.x();
    q.y_m = s.y();
    q.timestamp_us = t;
    c.push_back(q);
  }
  return c;
}

void registration(benchmark::State& state) {
  const auto world = world_points();
  const auto cloud = scan_of(world);
  double assoc = 0.0, solve = 0.0;
  for (auto _ : state) {
    odo::ct_icp icp;
    icp.start(0, {}, Eigen::Vector3d(9.5, 0.0, 0.08), world);
    const auto r = icp.register_cloud(cloud);
    benchmark::DoNotOptimize(r.pose.x);
    assoc += r.times.association_ms;
    solve += r.times.solve_ms;
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["association_ms"] = assoc / n;
  state.counters["solve_ms"] = solve / n;
}
BENCHMARK(registration)->Unit(benchmark::kMillisecond);

void association_voxel(benchmark::State& state) {
  const auto world = world_points();
  odo::voxel_submap map(1.0, 3);
  map.insert(world);
  const auto cloud = scan_of(world);
  for (auto _ : state)
    for (const auto& p : cloud) benchmark::DoNotOptimize(map.nearest({p.x_m + 0.3, p.y_m}, 5.0));
}
BENCHMARK(association_voxel)->Unit(benchmark::kMicrosecond);

void association_brute_force(benchmark::State& state) {
  const auto world = world_points();
  odo::voxel_submap map(1.0, 3);
  map.insert(world);
  const auto pts = map.points();
  const auto cloud = scan_of(world);
  for (auto _ : state)
    for (const auto& p : cloud) {
      const Eigen::Vector2d q(p.x_m + 0.3, p.y_m);
      double best = 25.0;
      for (const auto& m : pts) best = std::min(best, (m - q).squaredNorm());
      benchmark::DoNotOptimize(best);
    }
}
BENCHMARK(association_brute_force)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
