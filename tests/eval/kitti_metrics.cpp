// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/eval/kitti_metrics.hpp>

#include "support/data.hpp"
#include "support/pose_files.hpp"

namespace eval = radar_extract::eval;
using radar_extract::se2;

namespace {

/// Straight line along x, `spacing` metres a frame, `n` poses, scaled by `scale`.
std::vector<se2> straight(std::size_t n, double spacing, double scale = 1.0) {
  std::vector<se2> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = se2{scale * spacing * static_cast<double>(i), 0, 0};
  return p;
}

/// Reference of test vector A's per-segment error: 1 m spacing, x1.01, last = first + L + 1.
double vector_a_segment(double length) { return 0.01 * (length + 1.0) / length; }

}  // namespace

TEST_CASE("kitti_metrics: test vector A (x1.01 scale at 1 m per frame)") {
  const auto gt = straight(1001, 1.0), est = straight(1001, 1.0, 1.01);
  for (const auto arithmetic :
       {eval::kitti_arithmetic::devkit_float, eval::kitti_arithmetic::double_precision}) {
    eval::kitti_options o;
    o.arithmetic = arithmetic;
    const auto r = eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(est), o);
    CHECK(r.segments.size() == 440);
    // float mode: the devkit's float division and accumulation leave ~1e-7 relative noise
    CHECK(r.translation_percent() ==
          doctest::Approx(1.0043588).epsilon(
              arithmetic == eval::kitti_arithmetic::devkit_float ? 1e-6 : 1e-7));
    CHECK(r.rotation_error == doctest::Approx(0.0));
    for (const auto& s : r.segments) {
      CHECK(s.last_frame == s.first_frame + static_cast<std::size_t>(s.length_m) + 1);
      CHECK(s.translation_per_m == doctest::Approx(vector_a_segment(s.length_m)).epsilon(1e-6));
    }
  }
  SUBCASE("step 4: same t, 1100 segments") {
    eval::kitti_options o;
    o.step_frames = 4;
    o.arithmetic = eval::kitti_arithmetic::double_precision;
    const auto r = eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(est), o);
    CHECK(r.segments.size() == 1100);
    CHECK(r.translation_percent() == doctest::Approx(1.0043588).epsilon(1e-7));
  }
}

TEST_CASE("kitti_metrics: test vector A2 (x1.01 at 0.1 m per frame)") {
  const auto gt = straight(10001, 0.1), est = straight(10001, 0.1, 1.01);
  eval::kitti_options o;
  o.arithmetic = eval::kitti_arithmetic::double_precision;
  const auto r = eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(est), o);
  CHECK(r.translation_percent() == doctest::Approx(1.0004359).epsilon(1e-6));
}

TEST_CASE("kitti_metrics: test vector B (heading bias 1e-4 rad per frame)") {
  const std::size_t n = 1001;
  const auto gt = straight(n, 1.0);
  std::vector<se2> est(n);
  // Unicycle: each 1 m step is taken along the current heading, then the heading turns.
  for (std::size_t i = 1; i < n; ++i) {
    const se2& p = est[i - 1];
    est[i] = se2{p.x + std::cos(p.theta), p.y + std::sin(p.theta), p.theta + 1e-4};
  }
  eval::kitti_options o;
  o.arithmetic = eval::kitti_arithmetic::double_precision;
  const auto r = eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(est), o);
  CHECK(r.translation_percent() == doctest::Approx(1.7775946).epsilon(1e-6));
  CHECK(r.rotation_deg_per_m() == doctest::Approx(0.0057546).epsilon(1e-5));
}

TEST_CASE("kitti_metrics: test vector C (pooled over two sequences)") {
  const auto g1 = straight(1001, 1.0), e1 = straight(1001, 1.0, 1.01);
  const auto g2 = straight(3001, 1.0), e2 = straight(3001, 1.0, 1.02);
  eval::kitti_options o;
  o.arithmetic = eval::kitti_arithmetic::double_precision;
  const std::vector<eval::kitti_result> seqs{
      eval::kitti_errors(std::span<const se2>(g1), std::span<const se2>(e1), o),
      eval::kitti_errors(std::span<const se2>(g2), std::span<const se2>(e2), o)};
  CHECK(seqs[0].segments.size() == 440);
  CHECK(seqs[1].segments.size() == 2040);
  CHECK(seqs[1].translation_percent() == doctest::Approx(2.0072094).epsilon(1e-7));
  const auto pooled = eval::pool(seqs);
  CHECK(pooled.segments.size() == 2480);
  CHECK(pooled.translation_percent() == doctest::Approx(1.8292843).epsilon(1e-7));
}

TEST_CASE("kitti_metrics: closed forms") {
  SUBCASE("identical trajectories give zero error") {
    std::vector<se2> gt(500);
    for (std::size_t i = 1; i < gt.size(); ++i)
      gt[i] = gt[i - 1] * se2{2.0, 0.1, 0.01 * std::sin(0.05 * static_cast<double>(i))};
    const auto r = eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(gt));
    REQUIRE(!r.empty());
    CHECK(r.translation_error < 1e-12);
    CHECK(r.rotation_error < 1e-12);
  }
  SUBCASE("a different world frame for the estimate changes nothing") {
    std::vector<se2> gt(400), est(400);
    const se2 offset{100.0, -20.0, 2.0};
    for (std::size_t i = 1; i < gt.size(); ++i)
      gt[i] = gt[i - 1] * se2{3.0, 0.0, 0.02 * std::cos(0.03 * static_cast<double>(i))};
    for (std::size_t i = 0; i < gt.size(); ++i)
      est[i] = offset * se2{gt[i].x * 1.03, gt[i].y * 1.03, gt[i].theta};
    std::vector<se2> est_plain(400);
    for (std::size_t i = 0; i < gt.size(); ++i)
      est_plain[i] = se2{gt[i].x * 1.03, gt[i].y * 1.03, gt[i].theta};
    eval::kitti_options o;
    o.arithmetic = eval::kitti_arithmetic::double_precision;
    const auto a = eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(est), o);
    const auto b = eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(est_plain), o);
    CHECK(a.translation_error == doctest::Approx(b.translation_error).epsilon(1e-9));
    CHECK(a.translation_percent() > 2.5);
    CHECK(a.translation_percent() < 3.2);
  }
  SUBCASE("constant 1% scale on a curved path gives 1% per segment up to overshoot") {
    std::vector<se2> gt(2000), est(2000);
    for (std::size_t i = 1; i < gt.size(); ++i) {
      gt[i] = gt[i - 1] * se2{0.5, 0.0, 0.004};
      est[i] = est[i - 1] * se2{0.505, 0.0, 0.004};
    }
    eval::kitti_options o;
    o.arithmetic = eval::kitti_arithmetic::double_precision;
    const auto r = eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(est), o);
    REQUIRE(!r.empty());
    for (const auto& s : r.segments) {
      // Error = 1% of the chord of the actual segment, which is at most L + one step long.
      const se2 d = gt[s.first_frame].inverse() * gt[s.last_frame];
      CHECK(s.translation_per_m * s.length_m ==
            doctest::Approx(0.01 * std::hypot(d.x, d.y)).epsilon(1e-9));
      CHECK(s.rotation_per_m < 1e-9);  // acos near 1: ~1e-8 rad noise
    }
  }
  SUBCASE("a constant heading rotation error of one segment is its angle / L") {
    // GT straight; estimate identical except the last pose of a 100 m segment is rotated.
    auto gt = straight(120, 1.0);
    auto est = gt;
    est[101].theta = 0.05;
    eval::kitti_options o;
    o.lengths_m = {100.0};
    o.step_frames = 1000;
    o.arithmetic = eval::kitti_arithmetic::double_precision;
    const auto r = eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(est), o);
    REQUIRE(r.segments.size() == 1);
    CHECK(r.segments[0].last_frame == 101);
    CHECK(r.segments[0].rotation_per_m == doctest::Approx(0.05 / 100.0));
    CHECK(r.segments[0].translation_per_m == doctest::Approx(0.0));
  }
}

TEST_CASE("kitti_metrics: per-length and per-speed breakdown") {
  const auto gt = straight(1001, 1.0), est = straight(1001, 1.0, 1.01);
  eval::kitti_options o;
  o.arithmetic = eval::kitti_arithmetic::double_precision;
  const auto r = eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(est), o);
  const auto by_len = eval::errors_by_length(r);
  REQUIRE(by_len.size() == 8);
  std::size_t total = 0;
  for (const auto& b : by_len) {
    CHECK(b.translation_error == doctest::Approx(vector_a_segment(b.key)));
    // first frames 0, 10, ... with first + L + 1 <= 1000
    CHECK(b.count == static_cast<std::size_t>((1000.0 - b.key - 1.0) / 10.0) + 1);
    total += b.count;
  }
  CHECK(total == r.segments.size());
  // Speeds are L / (0.1 (L + 2)): all just under 10 m/s -> the 8, 10 and 12 m/s bins.
  const auto by_speed = eval::errors_by_speed(r);
  REQUIRE(by_speed.size() == 2);
  CHECK(by_speed[0].key == 8.0);
  CHECK(by_speed[1].key == 10.0);
  CHECK(by_speed[0].count == r.segments.size());
  CHECK(by_speed[1].count == r.segments.size());
}

TEST_CASE("kitti_metrics: bad input names the problem") {
  const auto gt = straight(10, 1.0), est = straight(9, 1.0);
  CHECK_THROWS_AS((void)eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(est)),
                  radar_extract::input_error);
  eval::kitti_options o;
  o.step_frames = 0;
  CHECK_THROWS_WITH_AS(
      (void)eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(gt), o),
      doctest::Contains("step_frames"), radar_extract::input_error);
  auto nan = gt;
  nan[3].x = std::nan("");
  CHECK_THROWS_WITH_AS(
      (void)eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(nan)),
      doctest::Contains("pose 3"), radar_extract::input_error);
  // Too short for any 100 m segment: empty, zeros, no NaN.
  const auto r = eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(gt));
  CHECK(r.empty());
  CHECK(r.translation_error == 0.0);
}

// The devkit printed its rows with %f (6 decimals) from float values: we match every row and
// both means to half a printed unit (5e-7, plus 1e-9 for the parse) and frame/length exactly.
constexpr double kPrinted = 5e-7 + 1e-9;

TEST_CASE("kitti_metrics: reproduces the KITTI devkit on sequence 09") {
  const auto dir = radar_extract::test::data_dir("kitti_reference");
  if (!dir) return;
  const auto gt = radar_extract::test::read_kitti_matrices(*dir / "ground_truth/poses/09.txt");
  REQUIRE(gt.size() == 1591);
  for (const std::string name : {"leo09", "hz1_09", "gt09"}) {
    CAPTURE(name);
    const auto res_dir = *dir / "results" / name;
    const auto est =
        name == "gt09" ? gt : radar_extract::test::read_kitti_matrices(res_dir / "data/09.txt");
    const auto rows = radar_extract::test::read_devkit_rows(res_dir / "errors/09.txt");
    const auto stats = radar_extract::test::read_devkit_stats(res_dir / "stats.txt");
    REQUIRE(stats.size() == 2);
    const auto r = eval::kitti_errors(std::span<const Eigen::Matrix4d>(gt),
                                      std::span<const Eigen::Matrix4d>(est));
    REQUIRE(r.segments.size() == rows.size());
    double worst_t = 0, worst_r = 0, worst_speed = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& s = r.segments[i];
      CHECK(s.first_frame == rows[i].first_frame);
      CHECK(s.length_m == rows[i].len);
      worst_t = std::max(worst_t, std::abs(s.translation_per_m - rows[i].t));
      worst_r = std::max(worst_r, std::abs(s.rotation_per_m - rows[i].r));
      worst_speed = std::max(worst_speed, std::abs(s.speed_mps - rows[i].speed));
    }
    MESSAGE(name << ": worst row difference t " << worst_t << ", r " << worst_r << ", speed "
                 << worst_speed);
    CHECK(worst_t <= kPrinted);
    CHECK(worst_r <= kPrinted);
    CHECK(worst_speed <= kPrinted);
    CHECK(std::abs(r.translation_error - stats[0]) <= kPrinted);
    CHECK(std::abs(r.rotation_error - stats[1]) <= kPrinted);
    // Double arithmetic stays within the printed precision of the same numbers.
    eval::kitti_options dbl;
    dbl.arithmetic = eval::kitti_arithmetic::double_precision;
    const auto d = eval::kitti_errors(std::span<const Eigen::Matrix4d>(gt),
                                      std::span<const Eigen::Matrix4d>(est), dbl);
    CHECK(std::abs(d.translation_error - stats[0]) <= 2e-6);
    CHECK(std::abs(d.rotation_error - stats[1]) <= 2e-6);
    MESSAGE(name << ": devkit-float t " << r.translation_error << " r " << r.rotation_error
                 << "; double t " << d.translation_error << " r " << d.rotation_error);
  }
}

TEST_CASE("kitti_metrics: the planar evaluation holds for z-down and y-down sensor frames") {
  // A curved drive with a lateral drift: the SE(2) truth `g` and estimate `e` (z-up), and the
  // same motions of a z-down sensor (Boreas: T_enu = Rx(pi) T, as sim::to_enu_pose) and of a
  // y-down camera looking along z (KITTI: body axes permuted).
  std::vector<se2> g, e;
  se2 pg{}, pe{};
  for (int k = 0; k < 300; ++k) {
    g.push_back(pg);
    e.push_back(pe);
    const se2 step{2.0, 0.0, 0.01 * std::sin(k / 20.0)};
    pg = pg * step;
    pe = pe * se2{2.0, 0.02, step.theta};
  }
  const auto expected = eval::kitti_errors(std::span<const se2>(g), std::span<const se2>(e));
  REQUIRE(expected.translation_error > 0.005);

  Eigen::Isometry3d flip = Eigen::Isometry3d::Identity();
  flip.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  Eigen::Isometry3d cam = Eigen::Isometry3d::Identity();  // body (x, y, z) -> camera (z, x, y)
  cam.linear() << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  radar_extract::trajectory gz, ez, gcam, ecam;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto t = static_cast<std::int64_t>(i);
    // The estimate of a z-down sensor lives in its first body frame: z-up coordinates.
    gz.push_back({t, flip * g[i].to_se3()});
    ez.push_back({t, e[i].to_se3()});
    gcam.push_back({t, cam * g[i].to_se3() * cam.inverse()});
    ecam.push_back({t, cam * e[i].to_se3() * cam.inverse()});
  }
  CHECK(eval::detect_plane_normal(gz) == eval::plane_normal::z);
  CHECK(eval::detect_plane_normal(gcam) == eval::plane_normal::y);
  for (const auto& [gt, est] : {std::pair{&gz, &ez}, std::pair{&gcam, &ecam}}) {
    const auto r = eval::kitti_errors_planar(*gt, *est);
    CHECK(r.segments.size() == expected.segments.size());
    CHECK(r.translation_error == doctest::Approx(expected.translation_error).epsilon(1e-5));
    CHECK(r.rotation_error == doctest::Approx(expected.rotation_error).epsilon(1e-4));
  }
  // The world-frame projection of the z-down truth mirrors its turns: far off.
  std::vector<se2> mirrored, flat;
  for (std::size_t i = 0; i < g.size(); ++i) {
    mirrored.push_back(gz[i].planar());
    flat.push_back(ez[i].planar());
  }
  const auto wrong = eval::kitti_errors(std::span<const se2>(mirrored), std::span<const se2>(flat));
  CHECK(wrong.translation_error > 3.0 * expected.translation_error);
  CHECK_THROWS_AS((void)eval::planar_trajectory(gz, eval::plane_normal::automatic),
                  radar_extract::input_error);
}
