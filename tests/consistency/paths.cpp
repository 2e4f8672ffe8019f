// SPDX-License-Identifier: BSD-3-Clause
// The same scans through every path a user can take: the built-in simulated dataset, the same
// sequence written to disk (as `simulate` does) and read through `boreas:`, and the real Oxford
// scans through `oxford:` and file by file (as `extract` reads them). Scans, ground truth,
// resolutions, presets, point counts, trajectories and KITTI figures must agree.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/eval/dataset_source.hpp>
#include <radar_extract/eval/kitti_metrics.hpp>
#include <radar_extract/eval/pyboreas_metrics.hpp>
#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/io/boreas_sequence.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/odometry/pipeline.hpp>
#include <radar_extract/odometry/trajectory_output.hpp>
#include <radar_extract/sim/enu_frame.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
namespace eval = radar_extract::eval;
namespace ex = radar_extract::extractors;
namespace odo = radar_extract::odometry;
namespace sim = radar_extract::sim;
using radar_extract::se2;
using radar_extract::stamped_pose;
using radar_extract::trajectory;

namespace {

constexpr std::size_t frames = 16;  // 4 s of driving: cheap, yet several KITTI segments below

/// What one path delivers: per frame the scan summary, truth, points; then the odometry.
struct path_result {
  std::vector<radar_extract::polar_scan<std::uint8_t>> scans;
  std::vector<se2> planar_truth;
  trajectory truth;  // T_world_sensor as the source has it (z-down for Boreas files)
  std::vector<std::size_t> points;
  trajectory estimate;
  std::string preset;
  double resolution = 0.0;
};

path_result run(eval::frame_sequence seq) {
  path_result r;
  r.preset = seq.preset();
  r.resolution = seq.range_resolution();
  const auto x = ex::make_extractor("kstrong", r.preset);
  odo::pipeline<ex::any_extractor> odometry(x);
  eval::source_frame f;
  while (seq.next(f)) {
    const auto res = odometry.process(f.scan.view());
    r.points.push_back(odometry.last_cloud().size());
    REQUIRE(f.truth.has_value());
    REQUIRE(f.planar_truth.has_value());
    r.truth.push_back(*f.truth);
    r.planar_truth.push_back(*f.planar_truth);
    r.estimate.push_back({res.timestamp_us, res.pose3});
    r.scans.push_back(f.scan);
  }
  return r;
}

/// Writes a simulated sequence in the Boreas layout exactly as the `simulate` program does.
void write_like_simulate(const sim::sequence_spec& spec, const std::filesystem::path& dir) {
  sim::sequence seq(spec);
  io::boreas_sequence_writer w(dir);
  sim::simulated_scan s;
  while (seq.next(s)) {
    auto rec = io::boreas_record_from_pose({s.truth.timestamp_us, sim::to_enu_pose(s.truth.pose)});
    const Eigen::Vector2d v = sim::to_enu_velocity(s.truth.pose, s.truth.velocity);
    rec.vel_east = v.x();
    rec.vel_north = v.y();
    rec.angvel_z = s.truth.velocity.yaw_rate_rps;
    w.write_frame(s.scan.view(), rec);
  }
}

eval::kitti_options short_segments() {
  eval::kitti_options o;
  o.lengths_m = {5.0, 10.0, 20.0};  // the sequences here are tens of metres long
  o.step_frames = 4;
  o.arithmetic = eval::kitti_arithmetic::double_precision;
  return o;
}

}  // namespace

TEST_CASE("consistency: built-in and simulate-to-disk-then-boreas: agree (F1 and F2)") {
  for (const char* name : {"sim-F1-short", "sim-F2-short"}) {
    CAPTURE(name);
    eval::dataset_options o;
    o.io.max_frames = frames;
    const auto spec = io::parse_dataset_spec(name);
    const path_result built_in = run(eval::open_sequence(spec, o));
    const auto dir = radar_extract::test::output_dir() / "consistency" / "paths" / name;
    std::filesystem::remove_all(dir);
    write_like_simulate(eval::open_sequence(spec, o).simulated()->spec(), dir);
    const path_result on_disk =
        run(eval::open_sequence(io::parse_dataset_spec("boreas:" + dir.string())));

    REQUIRE(on_disk.scans.size() == frames);
    REQUIRE(built_in.scans.size() == frames);
    CHECK(on_disk.resolution == built_in.resolution);
    CHECK(on_disk.preset == built_in.preset);
    CHECK(built_in.preset == (std::string(name) == "sim-F1-short" ? "paper-F1" : "paper-F2"));
    for (std::size_t k = 0; k < frames; ++k) {
      CAPTURE(k);
      CHECK(on_disk.scans[k] == built_in.scans[k]);  // samples, times, encoders, range
      // The z-down ENU truth converts back to the sensor-plane pose the simulator has.
      CHECK(on_disk.planar_truth[k].x ==
            doctest::Approx(built_in.planar_truth[k].x).epsilon(1e-12));
      CHECK(on_disk.planar_truth[k].y ==
            doctest::Approx(built_in.planar_truth[k].y).epsilon(1e-12));
      CHECK(std::abs(on_disk.planar_truth[k].theta - built_in.planar_truth[k].theta) < 1e-12);
      CHECK(on_disk.points[k] == built_in.points[k]);
      CHECK(on_disk.estimate[k].timestamp_us == built_in.estimate[k].timestamp_us);
      CHECK(on_disk.estimate[k].pose.isApprox(built_in.estimate[k].pose, 1e-12));
    }

    // KITTI figures: the z-down truth on disk and the simulator's truth give the same numbers,
    // through the planar projection (odometry, evaluate --planar) and pyboreas' metric
    // (evaluate --format boreas, compare_extractors).
    const auto ko = short_segments();
    const auto a = eval::kitti_errors_planar(built_in.truth, built_in.estimate, ko);
    const auto b = eval::kitti_errors_planar(on_disk.truth, on_disk.estimate, ko);
    eval::pyboreas_options po;
    po.lengths_m = ko.lengths_m;
    const auto c = eval::pyboreas_errors(on_disk.truth, on_disk.estimate, po);
    REQUIRE_FALSE(a.empty());
    CHECK(b.segments.size() == a.segments.size());
    CHECK(c.segments.size() == a.segments.size());
    CHECK(b.translation_error == doctest::Approx(a.translation_error).epsilon(1e-9));
    CHECK(b.rotation_error == doctest::Approx(a.rotation_error).epsilon(1e-9));
    CHECK(c.translation_error == doctest::Approx(a.translation_error).epsilon(1e-9));
    CHECK(c.rotation_error == doctest::Approx(a.rotation_error).epsilon(1e-9));
    // The estimate itself is good (a few cm per frame), so the figure is small.
    CHECK(a.translation_percent() < 10.0);
    MESSAGE(std::string(name) << ": KITTI " << a.translation_percent() << " % over "
                              << a.segments.size() << " short segments on every path");
  }
}

TEST_CASE("consistency: oxford: and file-by-file reading give the same scans and points") {
  const auto dir = radar_extract::test::data_dir("oxford_tiny");
  if (!dir) return;
  auto seq = eval::open_sequence(io::parse_dataset_spec("oxford:" + dir->string()));
  CHECK(seq.preset() == "defaults");
  CHECK(seq.range_resolution() == io::oxford_range_resolution);
  const auto x = ex::make_extractor("cen2018", "paper-F1");
  odo::pipeline<ex::any_extractor> odometry(x);
  const odo::ct_icp::settings icp;  // the pipeline's range filter
  eval::source_frame f;
  std::size_t k = 0;
  while (seq.next(f)) {
    CAPTURE(k);
    const auto file = dir->string() + "/radar/" + std::to_string(f.scan.timestamp_us()) + ".png";
    const auto direct = io::read_navtech_png(file);  // what `extract FILE` reads
    CHECK(direct == f.scan);
    const auto cloud = radar_extract::extract(x, direct.view());
    const auto r = odometry.process(f.scan.view());
    CHECK(odometry.last_cloud().size() == cloud.size());
    // Item 10: the ICP's count is the extractor's minus the points outside its range gate.
    std::size_t outside = 0;
    for (const auto& p : cloud)
      if (p.range_m < icp.association.min_range_m || p.range_m > icp.association.max_range_m)
        ++outside;
    if (k > 0) CHECK(r.points_used == cloud.size() - outside);
    ++k;
  }
  CHECK(k == 11);
}
