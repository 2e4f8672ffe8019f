// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <radar_extract/polar_scan.hpp>
#include <radar_extract/se2.hpp>
#include <radar_extract/sim/drive_generator.hpp>
#include <radar_extract/sim/radar_simulator.hpp>
#include <radar_extract/sim/sensor_profile.hpp>
#include <radar_extract/sim/trajectory.hpp>
#include <radar_extract/sim/urban_generator.hpp>

namespace radar_extract::sim {

/// Everything that defines a simulated sequence; the same spec gives the same bytes.
struct sequence_spec {
  std::string name = "sim";
  std::uint64_t seed = 1;  ///< scene, drive and sensor noise all derive from it
  urban_parameters city{};
  drive_parameters drive{};  ///< drive.length_m sets the sequence length
  sensor_profile sensor = profile_f2();
  std::size_t max_frames = 0;  ///< 0 = as many scans as the drive lasts
};

/// Ground truth of one scan. Poses are `T_world_sensor` (the sensor sits at the vehicle
/// origin); the scan pose is the pose at the scan timestamp, the time of azimuth
/// floor(M/2)-1 as in Boreas.
struct scan_ground_truth {
  std::int64_t timestamp_us = 0;
  se2 pose;
  body_velocity velocity;
  std::vector<std::int64_t> azimuth_times_us;
  std::vector<se2> azimuth_poses;
};

/// One produced scan and its ground truth.
struct simulated_scan {
  std::size_t index = 0;
  polar_scan<std::uint8_t> scan;
  scan_ground_truth truth;
};

/// @brief A streaming simulated sequence: generates the scene and the drive once, then
/// renders scan after scan on request (only the current scan is in memory). Scans are
/// contiguous revolutions from the start of the drive.
class sequence {
 public:
  explicit sequence(sequence_spec spec)
      : spec_(std::move(spec)),
        city_(generate_urban_scene(spec_.city, spec_.seed)),
        path_(generate_drive(city_.roads, spec_.drive, spec_.seed)),
        sim_(std::make_unique<radar_simulator>(city_.scene, spec_.sensor, spec_.seed)) {}

  /// A sequence over a user scene and trajectory.
  sequence(std::string name, const scene& world, trajectory path, sensor_profile sensor,
           std::uint64_t seed, std::size_t max_frames = 0)
      : path_(std::move(path)), sim_(std::make_unique<radar_simulator>(world, sensor, seed)) {
    spec_.name = std::move(name);
    spec_.seed = seed;
    spec_.sensor = std::move(sensor);
    spec_.max_frames = max_frames;
    city_.scene = world;
  }

  [[nodiscard]] const sequence_spec& spec() const noexcept { return spec_; }
  [[nodiscard]] const std::string& name() const noexcept { return spec_.name; }
  [[nodiscard]] const sim::scene& world() const noexcept { return city_.scene; }
  [[nodiscard]] const road_network& roads() const noexcept { return city_.roads; }
  [[nodiscard]] const trajectory& path() const noexcept { return path_; }
  [[nodiscard]] const sensor_profile& sensor() const noexcept { return sim_->profile(); }

  /// Number of scans.
  [[nodiscard]] std::size_t size() const noexcept {
    const double period = sim_->profile().period_s();
    auto n = static_cast<std::size_t>(std::floor(path_.duration_s() / period - 1e-9));
    if (spec_.max_frames > 0 && n > spec_.max_frames) n = spec_.max_frames;
    return n;
  }
  /// Start time (µs) of scan k.
  [[nodiscard]] std::int64_t scan_start_us(std::size_t k) const noexcept {
    return path_.start_us() + static_cast<std::int64_t>(std::llround(
                                  static_cast<double>(k) * sim_->profile().period_s() * 1e6));
  }

  /// Renders scan k into `out` (reusing its buffers). Throws input_error past the end.
  void render(std::size_t k, simulated_scan& out) {
    if (k >= size())
      throw input_error(
          "sequence " + spec_.name,
          "scan " + std::to_string(k) + " is past the end (" + std::to_string(size()) + " scans)");
    out.index = k;
    sim_->simulate(path_, scan_start_us(k), k, out.scan);
    auto& t = out.truth;
    const auto times = out.scan.timestamps_us();
    t.azimuth_times_us.assign(times.begin(), times.end());
    t.azimuth_poses.resize(times.size());
    for (std::size_t a = 0; a < times.size(); ++a) t.azimuth_poses[a] = path_.pose_at_us(times[a]);
    t.timestamp_us = out.scan.timestamp_us();
    t.pose = path_.pose_at_us(t.timestamp_us);
    t.velocity = path_.velocity_at_us(t.timestamp_us);
  }
  /// The next scan of the stream into `out`; false once the sequence is exhausted.
  bool next(simulated_scan& out) {
    if (cursor_ >= size()) return false;
    render(cursor_++, out);
    return true;
  }
  /// Restarts the stream.
  void rewind() noexcept { cursor_ = 0; }

 private:
  sequence_spec spec_;
  urban_scene city_;
  trajectory path_;
  std::unique_ptr<radar_simulator> sim_;
  std::size_t cursor_ = 0;
};

}  // namespace radar_extract::sim
