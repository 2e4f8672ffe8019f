// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/io/boreas_poses.hpp>
#include <radar_extract/io/detail/frame_range.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/polar_scan.hpp>
#include <radar_extract/stamped_pose.hpp>

namespace radar_extract::io {

/// Options of a Boreas sequence reader.
struct boreas_sequence_options {
  /// Overrides the range resolution of every frame (else: for 3360-bin frames, from the
  /// sequence date; other layouts as the Navtech reader decides).
  std::optional<double> range_resolution;
  std::optional<double> range_offset;  ///< overrides the -0.31 m Boreas offset
  std::uint32_t encoder_size = navtech_encoder_size;
  bool require_ground_truth = false;  ///< throw if applanix/radar_poses.csv is missing
};

namespace detail {

/// Sorted integer-stemmed `*.png` files of a folder: (timestamp, path).
inline std::vector<std::int64_t> timestamped_pngs(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    throw input_error(folder.string(), "folder not found");
  std::vector<std::int64_t> times;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".png") continue;
    if (const auto t = integer_stem(entry.path().stem().string())) times.push_back(*t);
  }
  std::sort(times.begin(), times.end());
  return times;
}

/// Unix microseconds of midnight UTC of the `boreas-YYYY-MM-DD-...` folder name, if any.
inline std::optional<std::int64_t> boreas_folder_date_us(const std::string& name) {
  if (name.size() < 17 || name.compare(0, 7, "boreas-") != 0) return std::nullopt;
  int y = 0;
  unsigned m = 0;
  unsigned d = 0;
  const char* p = name.data() + 7;
  if (std::from_chars(p, p + 4, y).ptr != p + 4 || name[11] != '-') return std::nullopt;
  if (std::from_chars(p + 5, p + 7, m).ptr != p + 7 || name[14] != '-') return std::nullopt;
  if (std::from_chars(p + 8, p + 10, d).ptr != p + 10) return std::nullopt;
  const std::chrono::year_month_day ymd{std::chrono::year{y}, std::chrono::month{m},
                                        std::chrono::day{d}};
  if (!ymd.ok()) return std::nullopt;
  const auto days = std::chrono::sys_days{ymd}.time_since_epoch().count();
  return static_cast<std::int64_t>(days) * 86400LL * 1000000LL;
}

}  // namespace detail

/// @brief A Boreas sequence folder (`radar/<timestamp_us>.png`,
/// `applanix/radar_poses.csv`), read lazily: the frame list and the ground truth are loaded
/// up front, scans one at a time (`next()` in order, or `read_frame(i)`), so a long
/// sequence never sits in memory.
///
/// The range resolution of 3360-bin (CIR204) frames comes from the sequence date (the
/// `boreas-YYYY-MM-DD-HH-MM` folder name, else the first frame's timestamp): 0.0596 m
/// before 2021-09-21, 0.04381 m after; `options.range_resolution` overrides it.
class boreas_sequence : public detail::sequential_frames<boreas_sequence> {
 public:
  /// Opens `folder`; throws input_error if `radar/` is missing or has no frames.
  explicit boreas_sequence(std::filesystem::path folder, boreas_sequence_options options = {})
      : folder_(std::move(folder)), options_(options) {
    times_ = detail::timestamped_pngs(folder_ / "radar");
    if (times_.empty())
      throw input_error((folder_ / "radar").string(), "no <timestamp>.png frames");
    const auto date = detail::boreas_folder_date_us(folder_.filename().string());
    date_resolution_ = boreas_range_resolution(date ? *date : times_.front());
    const auto gt = folder_ / "applanix" / "radar_poses.csv";
    std::error_code ec;
    if (std::filesystem::exists(gt, ec)) {
      ground_truth_ = read_boreas_poses(gt);
      std::sort(ground_truth_.begin(), ground_truth_.end(),
                [](const auto& a, const auto& b) { return a.timestamp_us() < b.timestamp_us(); });
    } else if (options_.require_ground_truth) {
      throw input_error(gt.string(), "file not found");
    }
  }

  /// The sequence folder.
  [[nodiscard]] const std::filesystem::path& folder() const noexcept { return folder_; }
  /// Number of radar frames.
  [[nodiscard]] std::size_t size() const noexcept { return times_.size(); }
  /// Frame timestamps (microseconds, the file names), increasing.
  [[nodiscard]] const std::vector<std::int64_t>& timestamps() const noexcept { return times_; }
  /// All rows of `applanix/radar_poses.csv` in time order (empty if the file is absent).
  [[nodiscard]] const std::vector<boreas_pose_record>& ground_truth() const noexcept {
    return ground_truth_;
  }
  /// The ground-truth row stamped exactly `timestamp_us`, if any.
  [[nodiscard]] std::optional<boreas_pose_record> ground_truth_at(std::int64_t timestamp_us) const {
    const auto it = std::lower_bound(
        ground_truth_.begin(), ground_truth_.end(), timestamp_us,
        [](const boreas_pose_record& r, std::int64_t t) { return r.timestamp_us() < t; });
    if (it == ground_truth_.end() || it->timestamp_us() != timestamp_us) return std::nullopt;
    return *it;
  }
  /// Ground-truth poses of the frames that have one (`planar`: pyboreas' 2D poses).
  [[nodiscard]] trajectory ground_truth_trajectory(bool planar = false) const {
    trajectory out;
    for (const auto t : times_)
      if (const auto r = ground_truth_at(t)) out.push_back(r->to_stamped_pose(planar));
    return out;
  }
  /// Range resolution 3360-bin frames get from the date (before any override).
  [[nodiscard]] double date_range_resolution() const noexcept { return date_resolution_; }

  /// Path of frame `i`.
  [[nodiscard]] std::filesystem::path frame_path(std::size_t i) const {
    return folder_ / "radar" / (std::to_string(times_.at(i)) + ".png");
  }
  /// Reads frame `i` (any order).
  [[nodiscard]] polar_scan<std::uint8_t> read_frame(std::size_t i) const {
    navtech_png_options o;
    o.range_resolution = options_.range_resolution;
    o.range_offset = options_.range_offset;
    o.encoder_size = options_.encoder_size;
    auto scan = read_navtech_png(frame_path(i), o);
    if (!options_.range_resolution && scan.bin_count() == boreas_bin_count)
      scan.set_range_resolution(date_resolution_);
    return scan;
  }

 private:
  std::filesystem::path folder_;
  boreas_sequence_options options_;
  std::vector<std::int64_t> times_;
  std::vector<boreas_pose_record> ground_truth_;
  double date_resolution_ = boreas_new_range_resolution;
};

/// @brief The range of a bin a boreas_sequence reader of a folder infers for frames of `bins`
/// range bins, the folder dated `date_us` (its `boreas-YYYY-MM-DD` name, else its first
/// frame's time): navtech_layout_range_of; nothing for a layout no reader knows.
[[nodiscard]] inline std::optional<navtech_layout_range> boreas_sequence_range(
    std::size_t bins, std::int64_t date_us) noexcept {
  return navtech_layout_range_of(bins, date_us);
}

/// @brief Writes frames in the Boreas layout: `radar/<timestamp_us>.png` per scan and one
/// `applanix/radar_poses.csv` row per frame that has a pose (written and flushed as it
/// goes, so a crash leaves a readable prefix).
///
/// The files do not store the range of a bin: readers infer it (boreas_sequence_range). So
/// the writer refuses a scan whose resolution or offset a reader of the folder would not
/// infer (an F1 0.0596 m scan dated after the 2021-09-21 firmware upgrade, an unknown bin
/// count...): what it writes reads back with the range it had, by construction.
class boreas_sequence_writer {
 public:
  /// Creates `folder/radar` and `folder/applanix` and the CSV header.
  explicit boreas_sequence_writer(std::filesystem::path folder) : folder_(std::move(folder)) {
    std::error_code ec;
    std::filesystem::create_directories(folder_ / "radar", ec);
    if (ec)
      throw input_error((folder_ / "radar").string(), "cannot create folder: " + ec.message());
    std::filesystem::create_directories(folder_ / "applanix", ec);
    if (ec)
      throw input_error((folder_ / "applanix").string(), "cannot create folder: " + ec.message());
    const auto csv = folder_ / "applanix" / "radar_poses.csv";
    poses_.open(csv, std::ios::trunc);
    if (!poses_) throw input_error(csv.string(), "cannot open file for writing");
    write_boreas_poses(poses_, std::span<const boreas_pose_record>{});
    poses_.flush();
  }

  /// Writes the scan as `radar/<scan.timestamp_us>.png` and, if given, its pose row
  /// (the record's time is set to the scan's, in microseconds).
  void write_frame(const polar_scan_view<std::uint8_t>& scan,
                   std::optional<boreas_pose_record> pose = std::nullopt) {
    const auto file = folder_ / "radar" / (std::to_string(scan.timestamp_us) + ".png");
    check_layout(scan, file);
    write_navtech_png(file, scan);
    if (pose) {
      pose->gps_time = scan.timestamp_us;
      pose->unit = gps_time_unit::microseconds;
      const std::span<const boreas_pose_record> row(&*pose, 1);
      write_rows(row);
    }
    ++frames_;
  }
  /// Writes the scan and the SE(3) pose `T_enu_radar` (converted as
  /// boreas_record_from_pose; velocities zero).
  void write_frame(const polar_scan_view<std::uint8_t>& scan, const Eigen::Isometry3d& pose) {
    write_frame(scan, boreas_record_from_pose({scan.timestamp_us, pose}));
  }
  /// Frames written so far.
  [[nodiscard]] std::size_t frames() const noexcept { return frames_; }
  /// The sequence folder.
  [[nodiscard]] const std::filesystem::path& folder() const noexcept { return folder_; }

 private:
  void check_layout(const polar_scan_view<std::uint8_t>& scan, const std::filesystem::path& file) {
    if (!date_us_) {
      const auto named = detail::boreas_folder_date_us(folder_.filename().string());
      date_us_ = named ? *named : scan.timestamp_us;
    }
    const auto expected = boreas_sequence_range(scan.bin_count, *date_us_);
    if (!expected)
      throw input_error(file.string(),
                        std::to_string(scan.bin_count) +
                            " range bins: no Navtech reader infers a range for that layout "
                            "(known: 3360 Boreas, 6848 Boreas-RT, 3768 Oxford)");
    const auto off = [](double a, double b) { return std::abs(a - b) > 1e-9; };
    if (off(scan.range_resolution, expected->range_resolution) ||
        off(scan.range_offset, expected->range_offset)) {
      std::ostringstream why;
      why.precision(6);
      why << "scan has " << scan.range_resolution << " m/bin, offset " << scan.range_offset
          << " m, but a reader of this folder infers " << expected->range_resolution
          << " m/bin, offset " << expected->range_offset << " m";
      if (scan.bin_count == boreas_bin_count)
        why << " (3360-bin Boreas frames take 0.0596 m/bin before the 2021-09-21 firmware "
               "upgrade, 0.04381 m/bin from then; this folder is dated "
            << (*date_us_ < boreas_resolution_upgrade_us ? "before" : "after")
            << " it): give the sequence a start time on the profile's side of that date";
      throw input_error(file.string(), why.str());
    }
  }

  void write_rows(std::span<const boreas_pose_record> rows) {
    // Reuse the writer's row format without repeating the header.
    std::ostringstream text;
    write_boreas_poses(text, rows);
    const std::string s = text.str();
    poses_ << s.substr(s.find('\n') + 1);
    poses_.flush();
    detail::check_written(poses_, (folder_ / "applanix" / "radar_poses.csv").string());
  }

  std::filesystem::path folder_;
  std::ofstream poses_;
  std::size_t frames_ = 0;
  std::optional<std::int64_t> date_us_;  ///< the folder's date, fixed by the first frame
};

}  // namespace radar_extract::io
