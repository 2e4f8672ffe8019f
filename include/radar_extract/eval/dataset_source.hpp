// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/io/dataset_spec.hpp>
#include <radar_extract/io/sensor_plane_pose.hpp>
#include <radar_extract/parameter.hpp>
#include <radar_extract/polar_scan.hpp>
#include <radar_extract/se2.hpp>
#include <radar_extract/sim/dataset.hpp>
#include <radar_extract/sim/sequence.hpp>
#include <radar_extract/stamped_pose.hpp>

namespace radar_extract::eval {

/// @brief Options of open_dataset: the settings programs expose as `io.*` and `sim.*`.
struct dataset_options {
  io::recorded_options io;  ///< range overrides of recorded scans; max_frames for every kind
  /// Simulated: which sequence, a name or an index into the dataset's full list (training
  /// first, as `simulate --list` numbers them); overrides a `/SEQUENCE` in the spec. Empty:
  /// every sequence of `split`.
  std::string sequence;
  /// Simulated, no sequence named: the split to take (nullopt = all sequences).
  std::optional<sim::split> split = sim::split::testing;
  double speed_mps = 0.0;  ///< simulated: constant cruise speed instead of the drive's (0 = keep)
  double length_m = 0.0;   ///< simulated: drive length (0 = keep)

  /// The `sim.KEY` text parameters (programs' `--param sim.KEY=VALUE`): speed_mps, length_m,
  /// sequence (simulated datasets only) and max_frames (every dataset).
  [[nodiscard]] static parameter_table<dataset_options> parameters();
  /// Whether a parameter applies to simulated datasets only.
  [[nodiscard]] static bool simulated_only(std::string_view key) { return key != "max_frames"; }
};

namespace detail {

/// A simulated drive's override: a value within `range`, or 0 for "keep the drive's own".
[[nodiscard]] inline parameter<dataset_options> drive_override(std::string name, std::string help,
                                                               double dataset_options::*member,
                                                               real_range range) {
  return {std::move(name),
          std::move(help),
          describe(range),
          [member, range](dataset_options& o, std::string_view v, const std::string& at) {
            o.*member = parse_real(v, at, range);
          },
          [member](const dataset_options& o) {
            return o.*member == 0.0 ? std::string("the drive's")
                                    : radar_extract::detail::value_text(o.*member);
          },
          [member, range](const dataset_options& o, const std::string& at) {
            if (o.*member != 0.0) (void)check_real(o.*member, at, range);
          }};
}

}  // namespace detail

inline parameter_table<dataset_options> dataset_options::parameters() {
  // A road vehicle's speeds; the whole drive (path and scene) is generated up front.
  constexpr real_range speed{
      .min = 0.0, .max = 60.0, .min_open = true, .max_reason = "the drive model's road speeds"};
  constexpr real_range length{
      .min = 0.0,
      .max = 100000.0,
      .min_open = true,
      .max_reason = "the whole drive is generated up front (100 km of path and scene)"};
  parameter_table<dataset_options> table{
      detail::drive_override("speed_mps", "constant cruise speed (m/s)",
                             &dataset_options::speed_mps, speed),
      detail::drive_override("length_m", "drive length (m)", &dataset_options::length_m, length),
      accessor_parameter<dataset_options>(
          "sequence", "one sequence: a name or an index into the dataset's list",
          "a sequence name or index (checked against the dataset)",
          [](const dataset_options& o) { return o.sequence.empty() ? "all" : o.sequence; },
          [](dataset_options& o, std::string_view v, const std::string&) {
            o.sequence = std::string(v);
          })};
  auto max_frames = nested_parameter(
      count_parameter<io::recorded_options>("max_frames", "read at most this many frames",
                                            &io::recorded_options::max_frames, {.min = 1}),
      &dataset_options::io);
  // 0, the default, reads every frame.
  max_frames.get = [](const dataset_options& o) {
    return o.io.max_frames == 0 ? std::string("all") : std::to_string(o.io.max_frames);
  };
  max_frames.check = {};
  table.push_back(std::move(max_frames));
  return table;
}

/// One frame of any source: the scan and, when known, its ground truth.
struct source_frame {
  polar_scan<std::uint8_t> scan;
  std::optional<stamped_pose> truth;  ///< `T_world_sensor` at the scan time, as the data has it
  std::optional<se2> planar_truth;    ///< io::sensor_plane_pose of truth: compose freely
};

/// @brief One sequence of any source (recorded folder or simulation), read in order.
class frame_sequence {
 public:
  /// A recorded sequence.
  explicit frame_sequence(io::recorded_sequence seq)
      : kind_(seq.kind()),
        name_(seq.name()),
        recorded_(std::make_shared<io::recorded_sequence>(std::move(seq))) {
    size_ = recorded_->size();
    period_s_ = recorded_->period_s();
    bins_ = recorded_->bin_count();
    resolution_ = recorded_->range_resolution();
  }
  /// A simulated sequence.
  explicit frame_sequence(const sim::sequence_spec& spec)
      : kind_(io::dataset_kind::simulated),
        name_(spec.name),
        simulated_(std::make_shared<sim::sequence>(spec)) {
    size_ = simulated_->size();
    period_s_ = simulated_->sensor().period_s();
    bins_ = simulated_->sensor().bin_count;
    resolution_ = simulated_->sensor().range_resolution_m;
  }

  [[nodiscard]] io::dataset_kind kind() const noexcept { return kind_; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  /// Frames it will deliver.
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] double period_s() const noexcept { return period_s_; }
  /// Range bins and metres per bin of its scans (as read, after any override).
  [[nodiscard]] std::size_t bin_count() const noexcept { return bins_; }
  [[nodiscard]] double range_resolution() const noexcept { return resolution_; }
  /// What `--preset auto` means for this sequence (io::auto_preset of its layout).
  [[nodiscard]] std::string preset() const { return io::auto_preset(bins_, resolution_); }
  /// The recorded sequence (nullptr for a simulated one).
  [[nodiscard]] const io::recorded_sequence* recorded() const noexcept { return recorded_.get(); }
  /// The simulated sequence (nullptr for a recorded one).
  [[nodiscard]] const sim::sequence* simulated() const noexcept { return simulated_.get(); }

  /// Frames delivered (or attempted: a frame that failed to read counts, so it can be skipped).
  [[nodiscard]] std::size_t position() const noexcept { return next_; }
  /// The last frame delivered or attempted, for messages: its file for a recorded sequence,
  /// `NAME scan K` (from 0) for a simulated one.
  [[nodiscard]] std::string last_frame() const {
    if (next_ == 0) return name_;
    if (recorded_) return recorded_->frame_path(next_ - 1).string();
    return name_ + " scan " + std::to_string(next_ - 1);
  }

  /// The next frame; false at the end. A frame that cannot be read throws and is passed
  /// over, so the next call reads the one after it.
  bool next(source_frame& f) {
    if (next_ >= size_) return false;
    if (simulated_) {
      ++next_;
      if (!simulated_->next(buffer_)) return false;
      std::swap(f.scan, buffer_.scan);
      f.truth = stamped_pose{buffer_.truth.timestamp_us, buffer_.truth.pose.to_se3()};
      f.planar_truth = buffer_.truth.pose;
    } else {
      const std::size_t i = next_++;  // advanced first: a bad scan can be skipped
      f.scan = recorded_->read_frame(i);
      f.truth = recorded_->ground_truth(i);
      f.planar_truth.reset();
      if (f.truth) f.planar_truth = io::sensor_plane_pose(f.truth->pose);
    }
    return true;
  }

 private:
  io::dataset_kind kind_;
  std::string name_;
  std::shared_ptr<io::recorded_sequence> recorded_;
  std::shared_ptr<sim::sequence> simulated_;
  sim::simulated_scan buffer_;
  std::size_t size_ = 0, next_ = 0, bins_ = 0;
  double period_s_ = 0.25, resolution_ = 0.0;
};

/// @brief The index into `d.sequences` of a sequence named `selector` or numbered so (the
/// full list, training first, as `simulate --list` prints it). @throws input_error listing
/// the sequences.
[[nodiscard]] inline std::size_t sim_sequence_index(const sim::dataset_info& d,
                                                    const std::string& selector) {
  for (std::size_t k = 0; k < d.sequences.size(); ++k)
    if (selector == d.sequences[k].spec.name || selector == std::to_string(k)) return k;
  std::string known;
  for (std::size_t k = 0; k < d.sequences.size(); ++k)
    known += (known.empty() ? "" : ", ") + std::to_string(k) + " " + d.sequences[k].spec.name;
  throw input_error("sequence '" + selector + "'", "not in " + d.name + " (" + known + ")");
}

/// @brief The first testing sequence of `d` (else its first): what a program that runs one
/// sequence takes when none is named (`simulate`, `odometry`).
[[nodiscard]] inline std::size_t sim_default_sequence(const sim::dataset_info& d) {
  for (std::size_t k = 0; k < d.sequences.size(); ++k)
    if (d.sequences[k].split == sim::split::testing) return k;
  if (d.sequences.empty()) throw input_error(d.name, "has no sequence");
  return 0;
}

/// The sequence specs a simulated spec selects, with the options' overrides applied.
[[nodiscard]] inline std::vector<sim::sequence_spec> sim_sequence_specs(
    const io::dataset_spec& spec, const dataset_options& options = {}) {
  const sim::dataset_info d = sim::dataset(spec.name);
  const std::string selector = !options.sequence.empty() ? options.sequence : spec.sequence;
  std::vector<sim::sequence_spec> out;
  if (!selector.empty()) {
    out.push_back(d.sequences[sim_sequence_index(d, selector)].spec);
  } else {
    for (const auto& q : d.sequences)
      if (!options.split || q.split == *options.split) out.push_back(q.spec);
    if (out.empty()) throw input_error("--dataset " + spec.text, "no sequence of that split");
  }
  for (auto& s : out) {
    if (options.speed_mps > 0.0) {
      s.drive.cruise_min_mps = s.drive.cruise_max_mps = s.drive.max_speed_mps = options.speed_mps;
      s.drive.turn_speed_mps = std::min(s.drive.turn_speed_mps, options.speed_mps);
    }
    if (options.length_m > 0.0) s.drive.length_m = options.length_m;
    if (options.io.max_frames > 0) s.max_frames = options.io.max_frames;
  }
  return out;
}

/// @brief Every sequence a dataset spec names (io::parse_dataset_spec forms): the sequence
/// folders of `oxford:`, `boreas:` and `radiate:` specs (DIR or its sub-folders), or the
/// selected sequences of a simulated dataset. Each resolves its own resolution and preset.
[[nodiscard]] inline std::vector<frame_sequence> open_dataset(const io::dataset_spec& spec,
                                                              const dataset_options& options = {}) {
  std::vector<frame_sequence> out;
  if (spec.kind == io::dataset_kind::simulated) {
    if (options.io.range_resolution || options.io.range_offset)
      throw input_error("io.range_resolution / io.range_offset",
                        "apply to recorded scans only; a simulated dataset's sensor fixes them");
    for (const auto& s : sim_sequence_specs(spec, options)) out.emplace_back(s);
    return out;
  }
  for (const auto& folder : io::sequence_folders(spec))
    out.emplace_back(io::recorded_sequence(spec.kind, folder, options.io));
  return out;
}

/// open_dataset of a spec given as text.
[[nodiscard]] inline std::vector<frame_sequence> open_dataset(std::string_view spec,
                                                              const dataset_options& options = {}) {
  return open_dataset(io::parse_dataset_spec(spec), options);
}

/// @brief The one sequence a spec names, for programs that run one (`odometry`): a simulated
/// dataset without a selector gives sim_default_sequence; a recorded folder of several
/// sequences is refused with their names.
[[nodiscard]] inline frame_sequence open_sequence(const io::dataset_spec& spec,
                                                  dataset_options options = {}) {
  if (spec.kind == io::dataset_kind::simulated && options.sequence.empty() &&
      spec.sequence.empty()) {
    const sim::dataset_info d = sim::dataset(spec.name);
    options.sequence = d.sequences[sim_default_sequence(d)].spec.name;
  }
  std::vector<frame_sequence> all = open_dataset(spec, options);
  if (all.size() != 1) {
    std::string names;
    for (const auto& s : all) names += (names.empty() ? "" : ", ") + s.name();
    throw input_error("--dataset " + spec.text, "holds " + std::to_string(all.size()) +
                                                    " sequences (" + names + "); name one");
  }
  return std::move(all.front());
}

}  // namespace radar_extract::eval
