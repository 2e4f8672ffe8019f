// SPDX-License-Identifier: BSD-3-Clause
// compare_extractors: where a study's scans come from (built-in simulated datasets or Boreas
// folders), each sequence with its own firmware, preset and data fingerprint.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/study_unit.hpp>
#include <radar_extract/io/boreas_sequence.hpp>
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

/// @brief One sequence of a study: where its scans come from, its firmware ("F1", "F2" or ""
/// when unknown) and the preset `--preset auto` resolves to for this very sequence.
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

class boreas_source final : public sequence_source {
 public:
  boreas_source(const std::filesystem::path& dir, std::string dataset)
      : boreas_source(std::make_shared<io::boreas_sequence>(dir), dir, std::move(dataset)) {}
  [[nodiscard]] std::size_t size() const override { return seq_->size(); }
  [[nodiscard]] std::vector<frame> frames(std::size_t count) const override {
    std::vector<frame> out;
    for (std::size_t k = 0; k < std::min(count, size()); ++k) out.push_back(frame_at(k));
    return out;
  }
  [[nodiscard]] frame frame_at(std::size_t k) const override {
    frame f;
    f.scan = seq_->read_frame(k);
    if (const auto gt = seq_->ground_truth_at(f.scan.timestamp_us()))
      f.truth = io::sensor_plane_pose(gt->pose());  // z-down Boreas radar: the sensor's plane
    return f;
  }

 private:
  boreas_source(std::shared_ptr<io::boreas_sequence> seq, const std::filesystem::path& dir,
                std::string dataset)
      : sequence_source(dir.filename().string(), std::move(dataset),
                        seq->date_range_resolution() > 0.05 ? "F1" : "F2", false),
        seq_(std::move(seq)),
        dir_(dir) {}
  [[nodiscard]] std::string describe() const override {
    return "boreas:" + dir_.string() + ":scans=" + std::to_string(size());
  }
  std::shared_ptr<io::boreas_sequence> seq_;
  std::filesystem::path dir_;
};

/// The sequences of one `--dataset` entry: a built-in name (sim-F1, sim-F2, ...) with
/// `split` testing / training / all, or boreas:DIR (one sequence folder or a folder of them;
/// each sequence's firmware from its own date).
[[nodiscard]] inline std::vector<std::unique_ptr<sequence_source>> open_dataset(
    const std::string& dataset, const std::string& split) {
  std::vector<std::unique_ptr<sequence_source>> out;
  if (dataset.rfind("boreas:", 0) == 0) {
    const std::filesystem::path dir = dataset.substr(7);
    std::vector<std::filesystem::path> folders;
    if (std::filesystem::is_directory(dir / "radar")) {
      folders.push_back(dir);
    } else if (std::filesystem::is_directory(dir)) {
      for (const auto& e : std::filesystem::directory_iterator(dir))
        if (std::filesystem::is_directory(e.path() / "radar")) folders.push_back(e.path());
      std::sort(folders.begin(), folders.end());
    }
    if (folders.empty())
      throw radar_extract::input_error(dir.string(), "no Boreas sequence folder (radar/) found");
    for (const auto& f : folders) out.push_back(std::make_unique<boreas_source>(f, dataset));
    return out;
  }
  const sim::dataset_info info = sim::dataset(dataset);
  const std::string firmware = dataset.find("F1") != std::string::npos   ? "F1"
                               : dataset.find("F2") != std::string::npos ? "F2"
                                                                         : "";
  for (const auto& q : info.sequences) {
    const bool train = q.split == sim::split::training;
    if (split == "all" || (split == "training") == train)
      out.push_back(std::make_unique<simulated_source>(q.spec, dataset, firmware, train));
  }
  if (out.empty())
    throw radar_extract::input_error("--split " + split, "no such sequences in " + dataset);
  return out;
}

}  // namespace study
