// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/io/boreas_sequence.hpp>
#include <radar_extract/io/navtech_png.hpp>
#include <radar_extract/io/oxford_sequence.hpp>
#include <radar_extract/io/radiate.hpp>
#include <radar_extract/polar_scan.hpp>
#include <radar_extract/stamped_pose.hpp>

namespace radar_extract::io {

/// Where a dataset's scans come from.
enum class dataset_kind { oxford, boreas, radiate, simulated };

/// The name of a kind as written in a spec ("oxford", "boreas", "radiate", "sim").
[[nodiscard]] inline const char* to_string(dataset_kind k) noexcept {
  switch (k) {
    case dataset_kind::oxford:
      return "oxford";
    case dataset_kind::boreas:
      return "boreas";
    case dataset_kind::radiate:
      return "radiate";
    case dataset_kind::simulated:
      break;
  }
  return "sim";
}

/// The forms a dataset spec can take (for help texts and error messages).
inline constexpr std::string_view dataset_spec_forms =
    "oxford:DIR, boreas:DIR, radiate:DIR (DIR a sequence folder or a folder of them), or a "
    "simulated dataset sim-NAME[/SEQUENCE] (sim-F1, sim-F2, sim-F1-short, sim-F2-short, "
    "sim-oxford; SEQUENCE a name or an index as `simulate --list` shows)";

/// @brief A parsed dataset spec: `oxford:DIR`, `boreas:DIR`, `radiate:DIR` or
/// `sim-NAME[/SEQUENCE]`. The one syntax every program and the bindings accept.
struct dataset_spec {
  dataset_kind kind = dataset_kind::simulated;
  std::filesystem::path folder;  ///< recorded kinds: DIR
  std::string name;              ///< simulated: the dataset name (`sim-F2`)
  std::string sequence;          ///< simulated: the `/SEQUENCE` part, empty if none
  std::string text;              ///< the spec as given
};

/// @brief Parses a dataset spec. @throws input_error naming `where` and listing the valid
/// forms, e.g. for `oxfrd:DIR` or a bare folder.
[[nodiscard]] inline dataset_spec parse_dataset_spec(std::string_view text,
                                                     const std::string& where = "--dataset") {
  dataset_spec s;
  s.text = std::string(text);
  const auto bad = [&](const std::string& why) {
    return input_error(where + " " + s.text,
                       why + "; valid forms: " + std::string(dataset_spec_forms));
  };
  if (text.empty()) throw bad("empty dataset spec");
  if (text.rfind("sim-", 0) == 0) {
    const auto slash = text.find('/');
    s.name = std::string(text.substr(0, slash));
    if (slash != std::string_view::npos) {
      s.sequence = std::string(text.substr(slash + 1));
      if (s.sequence.empty()) throw bad("empty sequence after '/'");
    }
    return s;
  }
  const auto colon = text.find(':');
  if (colon == std::string_view::npos) {
    std::error_code ec;
    if (std::filesystem::is_directory(std::filesystem::path(std::string(text)), ec))
      throw bad("a folder needs its layout named (boreas:DIR, oxford:DIR or radiate:DIR)");
    throw bad("unknown dataset");
  }
  const std::string_view kind = text.substr(0, colon);
  if (kind == "oxford")
    s.kind = dataset_kind::oxford;
  else if (kind == "boreas")
    s.kind = dataset_kind::boreas;
  else if (kind == "radiate")
    s.kind = dataset_kind::radiate;
  else
    throw bad("unknown dataset kind '" + std::string(kind) + "'");
  s.folder = std::string(text.substr(colon + 1));
  if (s.folder.empty()) throw bad("no folder after '" + std::string(kind) + ":'");
  return s;
}

/// @brief True for text written as a dataset spec rather than a file or folder (for programs
/// that take either): `sim-...`, a recorded kind's `KIND:`, or any `WORD:...` whose colon
/// comes before the first '/' and that names no existing file, so that a typo such as
/// `oxfrd:DIR` reaches parse_dataset_spec and gets the valid forms instead of "no such file".
[[nodiscard]] inline bool looks_like_dataset_spec(std::string_view text) {
  if (text.rfind("sim-", 0) == 0) return true;
  for (const dataset_kind k : {dataset_kind::oxford, dataset_kind::boreas, dataset_kind::radiate})
    if (text.rfind(std::string(to_string(k)) + ":", 0) == 0) return true;
  const auto colon = text.find(':');
  std::error_code ec;
  return colon != std::string_view::npos && colon > 0 && colon < text.find('/') &&
         !std::filesystem::exists(std::filesystem::path(std::string(text)), ec);
}

/// @brief True when `folder` is one sequence of a recorded kind: `radar/` (Oxford, Boreas)
/// or `Navtech_Polar/` (RADIATE) inside it.
[[nodiscard]] inline bool is_sequence_folder(dataset_kind kind,
                                             const std::filesystem::path& folder) {
  std::error_code ec;
  const char* sub = kind == dataset_kind::radiate ? "Navtech_Polar" : "radar";
  return std::filesystem::is_directory(folder / sub, ec);
}

/// @brief The sequence folders of a recorded spec: DIR itself when it is a sequence, else
/// its sub-folders that are, sorted by name. @throws input_error if there are none.
[[nodiscard]] inline std::vector<std::filesystem::path> sequence_folders(const dataset_spec& spec) {
  if (spec.kind == dataset_kind::simulated)
    throw input_error("--dataset " + spec.text, "a simulated dataset has no folders");
  if (is_sequence_folder(spec.kind, spec.folder)) return {spec.folder};
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  if (std::filesystem::is_directory(spec.folder, ec))
    for (const auto& e : std::filesystem::directory_iterator(spec.folder))
      if (e.is_directory() && is_sequence_folder(spec.kind, e.path())) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  if (out.empty()) {
    const char* sub = spec.kind == dataset_kind::radiate ? "Navtech_Polar/" : "radar/";
    throw input_error(spec.folder.string(),
                      std::string(std::filesystem::is_directory(spec.folder, ec)
                                      ? "holds no "
                                      : "folder not found; expected a ") +
                          to_string(spec.kind) + " sequence (a folder with " + sub +
                          ") itself or in its sub-folders");
  }
  return out;
}

/// @brief The paper's parameter set for a sensor layout, what `--preset auto` means everywhere:
/// Boreas layouts (3360 or 6848 bins) at 0.0596 m/bin are F1 (`paper-F1`), at 0.04381 m/bin
/// F2 (`paper-F2`); anything else (Oxford, RADIATE, other sensors) `defaults`. Decided from the
/// scans' own layout, so built-in and on-disk copies of the same scans agree.
[[nodiscard]] inline std::string auto_preset(std::size_t bins, double range_resolution) {
  if (bins != boreas_bin_count && bins != boreas_rt_bin_count) return "defaults";
  if (std::abs(range_resolution - boreas_old_range_resolution) < 1e-6) return "paper-F1";
  if (std::abs(range_resolution - boreas_new_range_resolution) < 1e-6) return "paper-F2";
  return "defaults";
}

/// Options of a recorded sequence (the `io.*` and frame-limit settings of the programs).
struct recorded_options {
  std::optional<double> range_resolution;  ///< overrides every frame's (io.range_resolution)
  std::optional<double> range_offset;      ///< overrides every frame's (io.range_offset)
  std::size_t max_frames = 0;              ///< read at most this many frames (0 = all)
};

/// @brief One recorded sequence of any layout the library reads (Oxford, Boreas, RADIATE),
/// read lazily with the same overrides whatever the layout. Ground truth is `T_world_sensor`
/// at the frame time as the dataset defines it: Oxford `T_first_k` (z-up), Boreas pyboreas'
/// 2D pose (ENU, z-down; convert with sensor_plane_pose, not se2::from_se3), RADIATE none.
class recorded_sequence {
 public:
  recorded_sequence(dataset_kind kind, std::filesystem::path folder, recorded_options options = {})
      : kind_(kind), folder_(std::move(folder)), options_(options) {
    if (options_.range_resolution &&
        !(*options_.range_resolution > 0.0 && std::isfinite(*options_.range_resolution)))
      throw input_error("io.range_resolution", "must be a positive finite number");
    if (options_.range_offset && !std::isfinite(*options_.range_offset))
      throw input_error("io.range_offset", "must be finite");
    switch (kind_) {
      case dataset_kind::oxford: {
        oxford_sequence_options o;
        o.png.range_resolution = options_.range_resolution;
        o.png.range_offset = options_.range_offset;
        oxford_.emplace(folder_, o);
        times_ = oxford_->timestamps();
        break;
      }
      case dataset_kind::boreas: {
        boreas_sequence_options o;
        o.range_resolution = options_.range_resolution;
        o.range_offset = options_.range_offset;
        boreas_.emplace(folder_, o);
        times_ = boreas_->timestamps();
        break;
      }
      case dataset_kind::radiate: {
        radiate_ = read_radiate_timestamps(folder_ / "Navtech_Polar.txt");
        if (radiate_.empty())
          throw input_error((folder_ / "Navtech_Polar.txt").string(), "no frames listed");
        for (const auto& f : radiate_) times_.push_back(f.timestamp_us);
        break;
      }
      case dataset_kind::simulated:
        throw input_error(folder_.string(), "recorded_sequence: not a recorded kind");
    }
    size_ = options_.max_frames > 0 ? std::min(options_.max_frames, times_.size()) : times_.size();
    // The layout as read: the frame decides, after the overrides (never a rule of thumb).
    const auto first = read_frame(0);
    bins_ = first.bin_count();
    resolution_ = first.range_resolution();
    offset_ = first.range_offset();
  }

  [[nodiscard]] dataset_kind kind() const noexcept { return kind_; }
  [[nodiscard]] const std::filesystem::path& folder() const noexcept { return folder_; }
  /// The folder's name.
  [[nodiscard]] std::string name() const { return folder_.filename().string(); }
  /// Frames to read (after max_frames).
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  /// Frame times (microseconds) of the frames to read.
  [[nodiscard]] std::vector<std::int64_t> timestamps() const {
    return {times_.begin(), times_.begin() + static_cast<std::ptrdiff_t>(size_)};
  }
  /// Mean frame period from the frame times (0.25 s for a single frame).
  [[nodiscard]] double period_s() const noexcept {
    if (times_.size() < 2) return 0.25;
    return 1e-6 * static_cast<double>(times_.back() - times_.front()) /
           static_cast<double>(times_.size() - 1);
  }
  /// Range bins, metres per bin and range offset of the frames as read.
  [[nodiscard]] std::size_t bin_count() const noexcept { return bins_; }
  [[nodiscard]] double range_resolution() const noexcept { return resolution_; }
  [[nodiscard]] double range_offset() const noexcept { return offset_; }
  /// What `--preset auto` resolves to for this sequence (auto_preset of its layout).
  [[nodiscard]] std::string preset() const { return auto_preset(bins_, resolution_); }

  /// The file frame `i` is read from (for messages).
  [[nodiscard]] std::filesystem::path frame_path(std::size_t i) const {
    if (i >= times_.size()) throw input_error(folder_.string(), "frame index out of range");
    if (oxford_) return oxford_->frame_path(i);
    if (boreas_) return boreas_->frame_path(i);
    return radiate_frame_path(folder_, radiate_[i].frame);
  }

  /// Reads frame `i` (any order).
  [[nodiscard]] polar_scan<std::uint8_t> read_frame(std::size_t i) const {
    if (i >= times_.size()) throw input_error(folder_.string(), "frame index out of range");
    if (oxford_) return oxford_->read_frame(i);
    if (boreas_) return boreas_->read_frame(i);
    radiate_options o;
    if (options_.range_resolution) o.range_resolution = *options_.range_resolution;
    if (options_.range_offset) o.range_offset = *options_.range_offset;
    return read_radiate_png(radiate_frame_path(folder_, radiate_[i].frame),
                            radiate_[i].timestamp_us, o);
  }

  /// Ground truth `T_world_sensor` of frame `i`, if the dataset has one for it.
  [[nodiscard]] std::optional<stamped_pose> ground_truth(std::size_t i) const {
    if (oxford_) {
      if (oxford_->ground_truth().empty()) return std::nullopt;
      return oxford_->ground_truth().at(i);
    }
    if (boreas_) {
      if (const auto r = boreas_->ground_truth_at(times_.at(i))) return r->to_stamped_pose(true);
      return std::nullopt;
    }
    return std::nullopt;
  }

 private:
  dataset_kind kind_;
  std::filesystem::path folder_;
  recorded_options options_;
  std::optional<oxford_sequence> oxford_;
  std::optional<boreas_sequence> boreas_;
  std::vector<radiate_frame_time> radiate_;
  std::vector<std::int64_t> times_;
  std::size_t size_ = 0;
  std::size_t bins_ = 0;
  double resolution_ = 0.0;
  double offset_ = 0.0;
};

}  // namespace radar_extract::io
