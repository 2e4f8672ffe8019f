// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/io/detail/frame_range.hpp>
#include <radar_extract/io/detail/text_fields.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/io/oxford_odometry.hpp>
#include <radar_extract/polar_scan.hpp>
#include <radar_extract/stamped_pose.hpp>

namespace radar_extract::io {

/// One line of Oxford `radar.timestamps`: `<timestamp_us> <valid>`.
struct oxford_frame_time {
  std::int64_t timestamp_us = 0;
  std::int64_t valid = 1;  ///< the dataset's per-frame flag (1 = valid)

  friend bool operator==(const oxford_frame_time&, const oxford_frame_time&) = default;
};

/// @brief Reads Oxford `radar.timestamps` from a stream; times must increase.
/// @throws input_error naming `name`, the line and the field.
[[nodiscard]] inline std::vector<oxford_frame_time> read_oxford_timestamps(
    std::istream& in, const std::string& name) {
  detail::line_reader lines(in, name);
  std::string line;
  std::vector<std::string_view> fields;
  std::vector<oxford_frame_time> out;
  while (lines.next(line)) {
    if (detail::is_blank(line)) continue;
    detail::split_whitespace(line, fields);
    const std::string where = lines.where();
    detail::expect_fields(fields.size(), 2, where);
    oxford_frame_time f;
    f.timestamp_us = detail::parse_int64(fields[0], where, "timestamp");
    f.valid = detail::parse_int64(fields[1], where, "valid");
    if (!out.empty() && f.timestamp_us <= out.back().timestamp_us)
      throw input_error(where, "timestamps do not increase");
    out.push_back(f);
  }
  return out;
}

/// Reads an Oxford `radar.timestamps` file.
[[nodiscard]] inline std::vector<oxford_frame_time> read_oxford_timestamps(
    const std::filesystem::path& path) {
  auto in = detail::open_text(path);
  return read_oxford_timestamps(in, path.string());
}

/// Options of an Oxford sequence reader.
struct oxford_sequence_options {
  navtech_png_options png{};          ///< passed to the Navtech reader
  bool load_ground_truth = true;      ///< read and chain gt/radar_odometry.csv if present
  bool require_ground_truth = false;  ///< throw if it is missing
};

/// @brief An Oxford Radar RobotCar sequence folder (`radar/<timestamp_us>.png`,
/// `radar.timestamps`, `gt/radar_odometry.csv`), read lazily. The frame list comes from
/// `radar.timestamps` (else the PNG names). Ground truth is chained into absolute poses
/// `T_first_k` (first frame = identity) as the Oxford SDK does; see oxford_odometry.hpp
/// for the direction convention.
class oxford_sequence : public detail::sequential_frames<oxford_sequence> {
 public:
  /// Opens `folder`; throws input_error for a missing folder, an unreadable timestamps
  /// file, or ground truth that lacks a consecutive pair of the frames.
  explicit oxford_sequence(std::filesystem::path folder, oxford_sequence_options options = {})
      : folder_(std::move(folder)), options_(std::move(options)) {
    std::error_code ec;
    if (!std::filesystem::is_directory(folder_ / "radar", ec))
      throw input_error((folder_ / "radar").string(), "folder not found");
    const auto stamps = folder_ / "radar.timestamps";
    if (std::filesystem::exists(stamps, ec)) {
      frames_ = read_oxford_timestamps(stamps);
    } else {
      for (const auto& entry : std::filesystem::directory_iterator(folder_ / "radar")) {
        if (entry.path().extension() != ".png") continue;
        if (const auto t = detail::integer_stem(entry.path().stem().string()))
          frames_.push_back({*t, 1});
      }
      std::sort(frames_.begin(), frames_.end(),
                [](const auto& a, const auto& b) { return a.timestamp_us < b.timestamp_us; });
    }
    if (frames_.empty()) throw input_error(folder_.string(), "no radar frames");
    times_.reserve(frames_.size());
    for (const auto& f : frames_) times_.push_back(f.timestamp_us);
    const auto gt = folder_ / "gt" / "radar_odometry.csv";
    const bool have_gt = std::filesystem::exists(gt, ec);
    if (!have_gt && options_.require_ground_truth) throw input_error(gt.string(), "file not found");
    if (have_gt && options_.load_ground_truth) {
      const auto records = read_oxford_odometry(gt);
      ground_truth_ = chain_oxford_odometry(records, times_, gt.string());
      relative_ = oxford_relative_poses(records, times_, gt.string());
    }
  }

  /// The sequence folder.
  [[nodiscard]] const std::filesystem::path& folder() const noexcept { return folder_; }
  /// Number of radar frames.
  [[nodiscard]] std::size_t size() const noexcept { return times_.size(); }
  /// Frame timestamps (microseconds), increasing.
  [[nodiscard]] const std::vector<std::int64_t>& timestamps() const noexcept { return times_; }
  /// The `radar.timestamps` rows (with the valid flag).
  [[nodiscard]] const std::vector<oxford_frame_time>& frame_times() const noexcept {
    return frames_;
  }
  /// Absolute ground-truth poses `T_first_k`, one per frame (empty without ground truth).
  [[nodiscard]] const trajectory& ground_truth() const noexcept { return ground_truth_; }
  /// Frame-to-frame ground truth `T_{k-1,k}` (size() - 1 of them, or empty).
  [[nodiscard]] const std::vector<Eigen::Isometry3d>& relative_ground_truth() const noexcept {
    return relative_;
  }

  /// Path of frame `i`.
  [[nodiscard]] std::filesystem::path frame_path(std::size_t i) const {
    return folder_ / "radar" / (std::to_string(times_.at(i)) + ".png");
  }
  /// Reads frame `i` (any order).
  [[nodiscard]] polar_scan<std::uint8_t> read_frame(std::size_t i) const {
    return read_navtech_png(frame_path(i), options_.png);
  }

 private:
  std::filesystem::path folder_;
  oxford_sequence_options options_;
  std::vector<oxford_frame_time> frames_;
  std::vector<std::int64_t> times_;
  trajectory ground_truth_;
  std::vector<Eigen::Isometry3d> relative_;
};

}  // namespace radar_extract::io
