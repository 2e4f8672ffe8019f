// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <cstddef>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/eval/kitti_metrics.hpp>
#include <radar_extract/eval/pyboreas_metrics.hpp>
#include <radar_extract/io/boreas_benchmark_poses.hpp>
#include <radar_extract/io/boreas_poses.hpp>

#include "support/data.hpp"

namespace eval = radar_extract::eval;
using radar_extract::se2;

namespace {

std::vector<Eigen::Matrix4d> straight(std::size_t n, double scale) {
  std::vector<Eigen::Matrix4d> p(n, Eigen::Matrix4d::Identity());
  for (std::size_t i = 0; i < n; ++i) p[i](0, 3) = scale * static_cast<double>(i);
  return p;
}

// pyboreas' construction of the 3D ground truth (pyboreas/utils/odometry.py read_traj_file_gt):
// the io layer gives T_iv; the calibration and its orthogonalisation are pyboreas-specific.
// enforce_orthog (3D): rebuild columns 0 and 1 from the normalised columns 1 and 2.
Eigen::Matrix4d enforce_orthog(Eigen::Matrix4d t) {
  if (std::abs(t.block<3, 3>(0, 0).determinant() - 1.0) < 1e-10) return t;
  const Eigen::Vector3d c1 = t.block<3, 1>(0, 1).normalized(),
                        c2 = t.block<3, 1>(0, 2).normalized();
  const Eigen::Vector3d c0 = c1.cross(c2);
  t.block<3, 1>(0, 0) = c0;
  t.block<3, 1>(0, 1) = c2.cross(c0);
  t.block<3, 1>(0, 2) = c2;
  return t;
}

std::vector<Eigen::Matrix4d> pyboreas_gt(const std::filesystem::path& csv,
                                         const std::filesystem::path& calib) {
  Eigen::Matrix4d t_al;
  {
    std::ifstream in(calib);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) in >> t_al(r, c);
    REQUIRE(in);
  }
  t_al = enforce_orthog(t_al);
  std::vector<Eigen::Matrix4d> out;
  for (const auto& rec : radar_extract::io::read_boreas_poses(csv)) {
    // rec.pose() is pyboreas' T_iv; its T_vi = enforce_orthog(T_applanix_lidar inv(T_iv)).
    const Eigen::Matrix4d t_vi =
        enforce_orthog(t_al * eval::detail::rigid_inverse(rec.pose().matrix()));
    out.push_back(t_vi.inverse());  // our API takes T_world_k
  }
  return out;
}

std::vector<Eigen::Matrix4d> pyboreas_pred(const std::filesystem::path& file) {
  std::vector<Eigen::Matrix4d> out;
  for (const auto& p : radar_extract::io::read_boreas_benchmark_poses(file))
    out.push_back(enforce_orthog(p.pose.matrix()).inverse());  // the file holds T_k_0
  return out;
}

}  // namespace

TEST_CASE("pyboreas_metrics: test vector C, mean of sequence means") {
  eval::pyboreas_options o;
  o.dimension = eval::pyboreas_dimension::spatial;  // step 10 as in the test vector
  const auto g1 = straight(1001, 1.0), e1 = straight(1001, 1.01);
  const auto g2 = straight(3001, 1.0), e2 = straight(3001, 1.02);
  const std::vector<eval::kitti_result> seqs{eval::pyboreas_errors(g1, e1, o),
                                             eval::pyboreas_errors(g2, e2, o)};
  CHECK(seqs[0].translation_percent() == doctest::Approx(1.0043588).epsilon(1e-7));
  CHECK(seqs[1].translation_percent() == doctest::Approx(2.0072094).epsilon(1e-7));
  CHECK(eval::mean_of_sequences(seqs).translation_percent() ==
        doctest::Approx(1.5057841).epsilon(1e-7));
  CHECK(eval::pool(seqs).translation_percent() == doctest::Approx(1.8292843).epsilon(1e-7));
}

TEST_CASE("pyboreas_metrics: planar equals the double devkit procedure with step 4 on SE(2)") {
  std::vector<se2> gt(1200), est(1200);
  for (std::size_t i = 1; i < gt.size(); ++i) {
    const double k = static_cast<double>(i);
    gt[i] = gt[i - 1] * se2{1.0 + 0.2 * std::sin(0.01 * k), 0.02, 0.01 * std::sin(0.02 * k)};
    est[i] =
        est[i - 1] * se2{1.01 + 0.2 * std::sin(0.01 * k), 0.0, 0.01 * std::sin(0.02 * k) + 2e-4};
  }
  std::vector<Eigen::Matrix4d> g, e;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    g.push_back(gt[i].to_se3().matrix());
    e.push_back(est[i].to_se3().matrix());
  }
  const auto py = eval::pyboreas_errors(g, e);
  eval::kitti_options ko;
  ko.step_frames = 4;
  ko.arithmetic = eval::kitti_arithmetic::double_precision;
  const auto kt = eval::kitti_errors(std::span<const se2>(gt), std::span<const se2>(est), ko);
  REQUIRE(py.segments.size() == kt.segments.size());
  CHECK(py.translation_error == doctest::Approx(kt.translation_error).epsilon(1e-9));
  CHECK(py.rotation_error == doctest::Approx(kt.rotation_error).epsilon(1e-6));
  CHECK(py.translation_percent() > 0.5);
}

TEST_CASE("pyboreas_metrics: planar evaluation ignores z, roll and pitch errors") {
  const auto gt = straight(1001, 1.0);
  auto climb = gt, rolled = gt;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    climb[i](2, 3) = 0.01 * static_cast<double>(i);  // climbs 1 cm a metre
    rolled[i].block<3, 3>(0, 0) =
        Eigen::AngleAxisd(0.05 * std::sin(0.1 * static_cast<double>(i)), Eigen::Vector3d::UnitX())
            .toRotationMatrix();
  }
  eval::pyboreas_options planar, spatial;
  spatial.dimension = eval::pyboreas_dimension::spatial;
  planar.step_frames = 10;
  const auto pc = eval::pyboreas_errors(gt, climb, planar);
  const auto sc = eval::pyboreas_errors(gt, climb, spatial);
  CHECK(pc.translation_error < 1e-12);
  CHECK(sc.translation_percent() == doctest::Approx(1.0043588).epsilon(1e-6));
  const auto pr = eval::pyboreas_errors(gt, rolled, planar);
  const auto sr = eval::pyboreas_errors(gt, rolled, spatial);
  CHECK(pr.rotation_error < 1e-12);
  CHECK(pr.translation_error < 1e-12);
  CHECK(sr.rotation_error > 1e-5);
}

// pyboreas' own test: boreas-2021-08-05-13-34 (3D, lidar rate) is "close to kitti C++ results:
// 0.011094 0.000077"; its documentation gives 1.1093740 % and 0.0044210 deg/m.
TEST_CASE("pyboreas_metrics: reproduces the pyboreas demo result") {
  const auto dir = radar_extract::test::data_dir("pyboreas_demo");
  if (!dir) return;
  const std::string seq = "boreas-2021-08-05-13-34";
  const auto gt = pyboreas_gt(*dir / "gt" / seq / "applanix/lidar_poses.csv",
                              *dir / "gt" / seq / "calib/T_applanix_lidar.txt");
  const auto pred = pyboreas_pred(*dir / "pred/3d" / (seq + ".txt"));
  REQUIRE(gt.size() == pred.size());
  eval::pyboreas_options o;
  o.dimension = eval::pyboreas_dimension::spatial;
  const auto r = eval::pyboreas_errors(gt, pred, o);
  MESSAGE("pyboreas demo: " << r.translation_percent() << " % " << r.rotation_deg_per_m()
                            << " deg/m " << r.rotation_error << " rad/m over " << r.segments.size()
                            << " segments");
  CHECK(r.translation_percent() == doctest::Approx(1.1093740).epsilon(1e-6));
  CHECK(r.rotation_deg_per_m() == doctest::Approx(0.0044210).epsilon(1e-4));
  CHECK(r.rotation_error == doctest::Approx(0.000077).epsilon(0.01));
}
