// SPDX-License-Identifier: BSD-3-Clause
// KITTI figures agree whatever the file format (every writer/reader pair: TUM, KITTI, Boreas)
// and whatever the sensor frame convention (z-up, Boreas' z-down radar, KITTI's y-down
// camera), against a plain reference here that projects relative motions, never absolute
// poses; on a synthetic drive and on the real ground truth in ../shared/data.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/eval/kitti_metrics.hpp>
#include <radar_extract/eval/planar_projection.hpp>
#include <radar_extract/eval/pyboreas_metrics.hpp>
#include <radar_extract/eval/trajectory_interpolation.hpp>
#include <radar_extract/io/boreas_benchmark_poses.hpp>
#include <radar_extract/io/boreas_poses.hpp>
#include <radar_extract/io/kitti_poses.hpp>
#include <radar_extract/io/tum_poses.hpp>
#include <radar_extract/odometry/trajectory_output.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
namespace eval = radar_extract::eval;
namespace odo = radar_extract::odometry;
using radar_extract::se2;
using radar_extract::stamped_pose;
using radar_extract::trajectory;

namespace {

/// The reference: the KITTI procedure in double with each segment's motions projected on their
/// own (`from_se3(A_first^-1 A_last)` in the body frame, after a fixed axis change `p` that
/// takes the plane normal to z), path lengths in that plane (the planar figure's definition:
/// what the hand-flattened poses of a TUM or Boreas file give).
struct reference_result {
  double t = 0.0, r = 0.0;
  std::size_t segments = 0;
};
reference_result reference_planar(const trajectory& gt, const trajectory& est,
                                  const Eigen::Matrix3d& p, std::size_t step) {
  Eigen::Isometry3d axes = Eigen::Isometry3d::Identity();
  axes.linear() = p;
  std::vector<double> dist{0.0};
  const Eigen::Matrix3d to_plane = p * gt[0].pose.linear().transpose();  // first body frame
  for (std::size_t i = 1; i < gt.size(); ++i) {
    const Eigen::Vector3d d = to_plane * (gt[i].pose.translation() - gt[i - 1].pose.translation());
    dist.push_back(dist.back() + std::hypot(d.x(), d.y()));
  }
  const auto project = [&](const Eigen::Isometry3d& m) {
    return se2::from_se3(axes * m * axes.inverse());
  };
  reference_result out;
  for (std::size_t first = 0; first < gt.size(); first += step)
    for (const double len : {100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0}) {
      std::size_t last = first;
      while (last < gt.size() && !(dist[last] > dist[first] + len)) ++last;
      if (last == gt.size()) continue;
      const se2 g = project(gt[first].pose.inverse() * gt[last].pose);
      const se2 e = project(est[first].pose.inverse() * est[last].pose);
      const se2 err = e.inverse() * g;
      out.t += std::hypot(err.x, err.y) / len;
      out.r += std::abs(std::remainder(err.theta, 2.0 * std::numbers::pi)) / len;
      ++out.segments;
    }
  out.t /= static_cast<double>(out.segments);
  out.r /= static_cast<double>(out.segments);
  return out;
}

/// A drifting planar odometry of `gt` (z-down or z-up): each body-frame step scaled by 1.02
/// and turned by 0.002 rad more, chained from the identity (as `odometry` writes it).
trajectory drifting_estimate(const trajectory& gt) {
  trajectory est;
  se2 pose{};
  for (std::size_t k = 0; k < gt.size(); ++k) {
    if (k > 0) {
      se2 step = se2::from_se3(gt[k - 1].pose.inverse() * gt[k].pose);
      step.x *= 1.02;
      step.y *= 1.02;
      step.theta += 0.002;
      pose = pose * step;
    }
    est.push_back({gt[k].timestamp_us, pose.to_se3()});
  }
  return est;
}

/// A 1 km planar drive at 4 Hz in the Boreas form: ENU, radar z-down (roll pi).
trajectory boreas_like_drive() {
  trajectory t;
  double x = 0.0, y = 0.0, h = 0.3;
  for (int k = 0; k < 400; ++k) {
    t.push_back({1640000000000000 + 250000LL * k,
                 io::boreas_pose_record::make_pose(x, y, 0.0, std::numbers::pi, 0.0, h)});
    // Uneven steps, so no segment end ties with a length (a tie would let rounding pick it).
    const double step = 2.5 + 0.3 * std::sin(k / 7.0) + 0.0123;
    h += 0.02 * std::sin(k / 30.0);
    x += step * std::cos(h);
    y += step * std::sin(h);
  }
  return t;
}

std::vector<radar_extract::odometry::scan_result> as_results(const trajectory& t) {
  std::vector<radar_extract::odometry::scan_result> out(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    out[i].timestamp_us = t[i].timestamp_us;
    out[i].pose3 = t[i].pose;
    out[i].pose = t[i].planar();
  }
  return out;
}

std::filesystem::path out_dir() {
  const auto d = radar_extract::test::output_dir() / "consistency" / "kitti";
  std::filesystem::create_directories(d);
  return d;
}

trajectory with_index_times(const std::vector<Eigen::Isometry3d>& poses) {
  trajectory t;
  for (std::size_t i = 0; i < poses.size(); ++i)
    t.push_back({static_cast<std::int64_t>(i), poses[i]});
  return t;
}

}  // namespace

TEST_CASE("consistency: z-down ground truth, every writer/reader pair, the same KITTI figure") {
  const trajectory gt = boreas_like_drive();
  const trajectory est = drifting_estimate(gt);
  const auto ref = reference_planar(gt, est, Eigen::Matrix3d::Identity(), 4);
  REQUIRE(ref.segments > 100);

  eval::kitti_options ko;
  ko.step_frames = 4;
  ko.arithmetic = eval::kitti_arithmetic::double_precision;
  const auto in_memory = eval::kitti_errors_planar(gt, est, ko);
  CHECK(eval::detect_plane_normal(gt) == eval::plane_normal::z);
  CHECK(in_memory.segments.size() == ref.segments);
  CHECK(in_memory.translation_error == doctest::Approx(ref.t).epsilon(1e-9));
  CHECK(in_memory.rotation_error == doctest::Approx(ref.r).epsilon(1e-9));
  // The drift is 2 % of length plus the heading error's lateral share: a few percent, where the
  // world-frame projection of the z-down truth mirrored every turn.
  CHECK(in_memory.translation_percent() > 2.0);
  CHECK(in_memory.translation_percent() < 20.0);

  // Files, as `odometry --format tum|kitti|boreas` writes the estimate and as a user converts
  // the ground truth; read back as `evaluate` reads them.
  const auto d = out_dir();
  const auto results = as_results(est);
  for (const auto f :
       {odo::trajectory_format::tum, odo::trajectory_format::kitti, odo::trajectory_format::boreas})
    odo::write_trajectory(d / ("est." + std::to_string(static_cast<int>(f))), results, f);
  io::write_tum_poses(d / "gt.tum", gt);
  std::vector<Eigen::Isometry3d> gt_poses;
  std::vector<io::boreas_pose_record> gt_records;
  for (const auto& p : gt) {
    gt_poses.push_back(p.pose);
    gt_records.push_back(io::boreas_record_from_pose(p));
  }
  io::write_kitti_poses(d / "gt.kitti", gt_poses);
  io::write_boreas_poses(d / "radar_poses.csv", gt_records);

  const trajectory tum_gt = io::read_tum_poses(d / "gt.tum");
  const trajectory tum_est = io::read_tum_poses(d / "est.0");
  const auto tum = eval::kitti_errors_planar(tum_gt, tum_est, ko);
  const auto kitti =
      eval::kitti_errors_planar(with_index_times(io::read_kitti_poses(d / "gt.kitti")),
                                with_index_times(io::read_kitti_poses(d / "est.1")), ko);
  trajectory b_gt;
  for (const auto& r : io::read_boreas_poses(d / "radar_poses.csv"))
    b_gt.push_back(r.to_stamped_pose(true));
  trajectory b_est = io::read_boreas_benchmark_poses(d / "est.2");
  for (auto& p : b_est) p.pose = p.pose.inverse();  // T_k_0 -> T_0_k, as evaluate does
  const auto boreas = eval::pyboreas_errors(b_gt, b_est);
  for (const auto* r : {&tum, &kitti, &boreas}) {
    CHECK(r->segments.size() == ref.segments);
    CHECK(r->translation_error == doctest::Approx(ref.t).epsilon(1e-6));
    CHECK(r->rotation_error == doctest::Approx(ref.r).epsilon(1e-6));
  }
}

TEST_CASE("consistency: KITTI 09 camera poses, planar, through kitti and flattened formats") {
  const auto dir = radar_extract::test::data_dir("kitti_reference");
  if (!dir) return;
  const trajectory gt = with_index_times(io::read_kitti_poses(*dir / "ground_truth/poses/09.txt"));
  const trajectory est = with_index_times(io::read_kitti_poses(*dir / "results/leo09/data/09.txt"));
  // The camera is y-down and looks along z: the plane of motion is x-z.
  CHECK(eval::detect_plane_normal(gt) == eval::plane_normal::y);
  const auto planar = eval::kitti_errors_planar(gt, est);  // devkit floats, step 10
  CHECK(planar.segments.size() == 958);
  CHECK(planar.translation_percent() == doctest::Approx(0.5504).epsilon(1e-3));
  // The same poses flattened by hand (x' = z, y' = x, heading about y) as a user would write
  // them to TUM or Boreas form: the same figure.
  const auto flatten = [](const trajectory& t) {
    trajectory out;
    for (const auto& p : t) {
      const Eigen::Matrix3d r = p.pose.linear();
      const se2 s{p.pose.translation().z(), p.pose.translation().x(), std::atan2(r(0, 2), r(2, 2))};
      out.push_back({p.timestamp_us, s.to_se3()});
    }
    return out;
  };
  const auto flat = eval::kitti_errors_planar(flatten(gt), flatten(est));
  CHECK(flat.segments.size() == planar.segments.size());
  CHECK(flat.translation_error == doctest::Approx(planar.translation_error).epsilon(1e-5));
  CHECK(flat.rotation_error == doctest::Approx(planar.rotation_error).epsilon(1e-4));
  // The reference with the y -> z axis change, in double.
  Eigen::Matrix3d p;
  p << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  const auto ref = reference_planar(gt, est, p, 10);
  CHECK(ref.segments == 958);
  // Projecting each segment's motion on its own body plane (the reference) and every pose on
  // the first pose's plane (the library, and the hand-flattened files) differ where the drive
  // is not planar: 0.5402 % against 0.5504 % on KITTI 09's hills.
  CHECK(planar.translation_error == doctest::Approx(ref.t).epsilon(0.03));
  // Projected onto x-y instead (the old behaviour): 1.908 % over 710 segments.
  const auto wrong = eval::kitti_errors_planar(gt, est, {}, eval::plane_normal::z);
  CHECK(wrong.segments.size() == 710);
}

TEST_CASE("consistency: real Boreas ground truth (pyboreas demo), z-down, every path agrees") {
  const auto dir = radar_extract::test::data_dir("pyboreas_demo");
  if (!dir) return;
  for (const char* seq : {"boreas-2021-08-05-13-34", "boreas-2021-09-02-11-42"}) {
    CAPTURE(seq);
    const auto records = io::read_boreas_poses(*dir / "gt" / seq / "applanix/radar_poses.csv");
    trajectory gt, gt_full;
    for (const auto& r : records) {
      gt.push_back(r.to_stamped_pose(true));  // pyboreas' 2D truth, as boreas: reads it
      gt_full.push_back(r.to_stamped_pose(false));
    }
    const trajectory est = drifting_estimate(gt);
    const auto ref = reference_planar(gt, est, Eigen::Matrix3d::Identity(), 4);
    if (ref.segments == 0) continue;
    eval::kitti_options ko;
    ko.step_frames = 4;
    ko.arithmetic = eval::kitti_arithmetic::double_precision;
    const auto planar = eval::kitti_errors_planar(gt, est, ko);  // odometry, evaluate --planar
    const auto boreas = eval::pyboreas_errors(gt, est);          // evaluate --format boreas
    CHECK(planar.segments.size() == ref.segments);
    CHECK(planar.translation_error == doctest::Approx(ref.t).epsilon(1e-9));
    CHECK(boreas.translation_error == doctest::Approx(ref.t).epsilon(1e-9));
    CHECK(boreas.rotation_error == doctest::Approx(ref.r).epsilon(1e-9));
    // The full ENU poses (real roll, pitch, altitude), converted to TUM by a user: the plane
    // is the first frame's, a fraction of a degree off level, so nearly the same figure.
    const auto full = eval::kitti_errors_planar(gt_full, drifting_estimate(gt_full), ko);
    CHECK(full.translation_error == doctest::Approx(ref.t).epsilon(0.02));
    MESSAGE(std::string(seq) << ": " << planar.translation_percent() << " % over "
                             << planar.segments.size() << " segments; full 3D truth "
                             << full.translation_percent() << " %");
  }
}
