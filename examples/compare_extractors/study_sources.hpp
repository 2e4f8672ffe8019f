// SPDX-License-Identifier: BSD-3-Clause
// compare_extractors: where a study's scans come from (built-in simulated datasets or recorded
// folders: oxford:, boreas:, radiate:), each sequence with its own firmware, preset and data
// fingerprint. Resolved by the library's one resolver (eval::open_dataset,
// eval::sim_sequence_specs), as every program.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/dataset_source.hpp>
#include <radar_extract/eval/study_unit.hpp>
#include <radar_extract/io/dataset_spec.hpp>
#include <radar_extract/io/sensor_plane_pose.hpp>
#include <radar_extract/polar_scan.hpp>
#include <radar_extract/se2.hpp>
#include <radar_extract/sim/dataset.hpp>
#include <radar_extract/sim/sequence.hpp>
#include <radar_extract/version.hpp>

namespace study {

namespace sim = radar_extract::sim;
namespace io = radar_extract::io;
using radar_extract::polar_scan;
using radar_extract::se2;

/// One scan and, when known, its ground-truth planar pose.
struct frame {
  polar_scan<std::uint8_t> scan;
  std::optional<se2> truth;
};

/// The firmware a layout's `--preset auto` stands for: "F1" (paper-F1), "F2" (paper-F2) or ""
/// (defaults: Oxford, RADIATE, other sensors).
[[nodiscard]] inline std::string firmware_of(const std::string& auto_preset) {
  if (auto_preset == "paper-F1") return "F1";
  if (auto_preset == "paper-F2") return "F2";
  return "";
}

/// @brief One sequence of a study: where its scans come from, its firmware ("F1", "F2" or ""
/// when unknown) and the preset `--preset auto` resolves to for this very sequence
/// (io::auto_preset of its own layout, built in or on disk alike).
class sequence_source {
 public:
  virtual ~sequence_source() = default;
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] const std::string& dataset() const noexcept { return dataset_; }
  [[nodiscard]] const std::string& firmware() const noexcept { return firmware_; }
  [[nodiscard]] bool training() const noexcept { return training_; }
  /// The preset `auto` means here: paper-F1 / paper-F2 by firmware, else defaults.
  [[nodiscard]] std::string auto_preset() const {
    return firmware_.empty() ? "defaults" : "paper-" + firmware_;
  }
  /// Scans in the sequence (before --max-frames).
  [[nodiscard]] virtual std::size_t size() const = 0;
  /// The first `count` scans, in order (each scan produced once).
  [[nodiscard]] virtual std::vector<frame> frames(std::size_t count) const = 0;
  /// Scan `k` alone (for pictures).
  [[nodiscard]] virtual frame frame_at(std::size_t k) const = 0;
  /// What identifies the data: library version, the source's description and a hash of the
  /// first scan's bytes (so a changed simulator or folder gives new unit keys).
  [[nodiscard]] std::string fingerprint(std::size_t frames_used) const {
    const frame f = frame_at(0);
    const auto bytes = f.scan.view().samples;
    std::uint64_t h = radar_extract::eval::fnv1a64(describe());
    h = radar_extract::eval::fnv1a64(
        std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), h);
    char buf[96];
    std::snprintf(buf, sizeof buf, "v%d.%d.%d;frames=%zu;data=%016llx", RADAR_EXTRACT_VERSION_MAJOR,
                  RADAR_EXTRACT_VERSION_MINOR, RADAR_EXTRACT_VERSION_PATCH, frames_used,
                  static_cast<unsigned long long>(h));
    return buf;
  }

 protected:
  sequence_source(std::string name, std::string dataset, std::string firmware, bool training)
      : name_(std::move(name)),
        dataset_(std::move(dataset)),
        firmware_(std::move(firmware)),
        training_(training) {}
  [[nodiscard]] virtual std::string describe() const = 0;

 private:
  std::string name_, dataset_, firmware_;
  bool training_;
};

class simulated_source final : public sequence_source {
 public:
  simulated_source(sim::sequence_spec spec, std::string dataset, std::string firmware,
                   bool training)
      : sequence_source(spec.name, std::move(dataset), std::move(firmware), training),
        spec_(std::move(spec)),
        size_(sim::sequence(spec_).size()) {}
  [[nodiscard]] std::size_t size() const override { return size_; }
  [[nodiscard]] std::vector<frame> frames(std::size_t count) const override {
    sim::sequence seq(spec_);
    std::vector<frame> out(std::min(count, size_));
    sim::simulated_scan s;
    for (std::size_t k = 0; k < out.size(); ++k) {
      seq.render(k, s);
      out[k].scan = s.scan;
      out[k].truth = s.truth.pose;
    }
    return out;
  }
  [[nodiscard]] frame frame_at(std::size_t k) const override {
    sim::sequence seq(spec_);
    sim::simulated_scan s;
    seq.render(k, s);
    return {std::move(s.scan), s.truth.pose};
  }

 private:
  [[nodiscard]] std::string describe() const override {
    return "sim:" + spec_.name + ":seed=" + std::to_string(spec_.seed) +
           ":scans=" + std::to_string(size_);
  }
  sim::sequence_spec spec_;
  std::size_t size_;
};

/// A recorded sequence of any layout (io::recorded_sequence through eval::open_dataset).
class recorded_source final : public sequence_source {
 public:
  recorded_source(radar_extract::eval::frame_sequence seq, std::string dataset,
                  const io::recorded_options& overrides)
      : sequence_source(seq.name(), std::move(dataset), firmware_of(seq.preset()), false),
        seq_(std::move(seq)),
        overrides_(overrides) {}
  [[nodiscard]] std::size_t size() const override { return recorded().size(); }
  [[nodiscard]] std::vector<frame> frames(std::size_t count) const override {
    std::vector<frame> out;
    for (std::size_t k = 0; k < std::min(count, size()); ++k) out.push_back(frame_at(k));
    return out;
  }
  [[nodiscard]] frame frame_at(std::size_t k) const override {
    frame f;
    f.scan = recorded().read_frame(k);
    // In the sensor's own plane (Boreas' radar is z-down: not mirrored).
    if (const auto gt = recorded().ground_truth(k)) f.truth = io::sensor_plane_pose(gt->pose);
    return f;
  }

 private:
  [[nodiscard]] const io::recorded_sequence& recorded() const { return *seq_.recorded(); }
  [[nodiscard]] std::string describe() const override {
    // KIND:DIR:scans=N as before (existing unit keys stay valid); a range override is part
    // of the data.
    std::string d = std::string(io::to_string(recorded().kind())) + ":" +
                    recorded().folder().string() + ":scans=" + std::to_string(size());
    if (overrides_.range_resolution)
      d += ":resolution=" + std::to_string(*overrides_.range_resolution);
    if (overrides_.range_offset) d += ":offset=" + std::to_string(*overrides_.range_offset);
    return d;
  }
  radar_extract::eval::frame_sequence seq_;
  io::recorded_options overrides_;
};

/// True for a recorded dataset spec (oxford:, boreas:, radiate:), false for a simulated one.
[[nodiscard]] inline bool is_recorded(const std::string& dataset) {
  return io::parse_dataset_spec(dataset).kind != io::dataset_kind::simulated;
}

/// @brief The sequences of one `--dataset` entry (io::parse_dataset_spec forms): a built-in
/// dataset (sim-F1, sim-F2/SEQUENCE, ...; without a sequence, those of `split` testing /
/// training / all), or oxford:DIR, boreas:DIR, radiate:DIR (one sequence folder or a folder of
/// them, read with `overrides`; each sequence's firmware from its own layout).
[[nodiscard]] inline std::vector<std::unique_ptr<sequence_source>> open_dataset(
    const std::string& dataset, const std::string& split,
    const io::recorded_options& overrides = {}) {
  namespace eval = radar_extract::eval;
  std::vector<std::unique_ptr<sequence_source>> out;
  const io::dataset_spec spec = io::parse_dataset_spec(dataset);
  if (spec.kind != io::dataset_kind::simulated) {
    eval::dataset_options o;
    o.io = overrides;
    for (auto& q : eval::open_dataset(spec, o))
      out.push_back(std::make_unique<recorded_source>(std::move(q), dataset, overrides));
    return out;
  }
  if (overrides.range_resolution || overrides.range_offset)
    throw radar_extract::input_error(
        "--param io.*", "applies to recorded scans only; " + dataset + " is simulated");
  const sim::dataset_info info = sim::dataset(spec.name);
  eval::dataset_options o;
  o.split = split == "all"
                ? std::nullopt
                : std::optional(split == "training" ? sim::split::training : sim::split::testing);
  for (const auto& q : eval::sim_sequence_specs(spec, o)) {
    bool train = false;
    for (const auto& d : info.sequences)
      if (d.spec.name == q.name) train = d.split == sim::split::training;
    // What eval::frame_sequence::preset() gives, without generating the drive once more.
    const std::string firmware =
        firmware_of(io::auto_preset(q.sensor.bin_count, q.sensor.range_resolution_m));
    out.push_back(std::make_unique<simulated_source>(q, dataset, firmware, train));
  }
  if (out.empty())
    throw radar_extract::input_error("--split " + split, "no such sequences in " + dataset);
  return out;
}

}  // namespace study
