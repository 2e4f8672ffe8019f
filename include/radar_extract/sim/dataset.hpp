// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/sim/sensor_profile.hpp>
#include <radar_extract/sim/sequence.hpp>

namespace radar_extract::sim {

/// Role of a sequence in a dataset (tune on training, report on testing).
enum class split { training, testing };

/// A named sequence of a dataset.
struct dataset_sequence {
  sequence_spec spec;
  sim::split split = split::testing;
};

/// @brief A named, seeded, built-in dataset: sensor profile plus sequences with a split.
struct dataset_info {
  std::string name;
  std::string description;
  std::vector<dataset_sequence> sequences;

  /// The sequences of one split.
  [[nodiscard]] std::vector<sequence_spec> of(sim::split s) const {
    std::vector<sequence_spec> out;
    for (const auto& q : sequences)
      if (q.split == s) out.push_back(q.spec);
    return out;
  }
};

/// Names accepted by `dataset()`.
[[nodiscard]] inline std::vector<std::string> dataset_names() {
  return {"sim-F1", "sim-F2", "sim-F1-short", "sim-F2-short", "sim-oxford"};
}

/// @brief A built-in dataset by name:
/// - `sim-F1`, `sim-F2`: 3 sequences of about 1 km each (1 training, 2 testing), about
///   400 scans per sequence at ~10 m/s, with the F1 / F2 sensor profiles. F1 timestamps
///   fall before the Boreas firmware upgrade (2021-09-21), F2 after, so readers infer the
///   right resolution from the time as for real Boreas data.
/// - `sim-F1-short`, `sim-F2-short`: 1 training + 1 testing sequence of about 150 m.
/// - `sim-oxford`: 1 testing sequence of about 1 km with the Oxford-like profile.
[[nodiscard]] inline dataset_info dataset(std::string_view name) {
  struct variant {
    std::string_view name;
    std::string_view profile;
    std::int64_t epoch_us;
    std::uint64_t seed;
    double length_m;
    int train, test;
  };
  static constexpr variant variants[] = {
      {"sim-F1", "F1", 1620000000000000LL, 0xF1000, 1000.0, 1, 2},
      {"sim-F2", "F2", 1640000000000000LL, 0xF2000, 1000.0, 1, 2},
      {"sim-F1-short", "F1", 1620000000000000LL, 0xF1500, 150.0, 1, 1},
      {"sim-F2-short", "F2", 1640000000000000LL, 0xF2500, 150.0, 1, 1},
      {"sim-oxford", "oxford", 1547131046000000LL, 0x0F000, 1000.0, 0, 1},
  };
  for (const auto& v : variants) {
    if (v.name != name) continue;
    dataset_info d;
    d.name = std::string(v.name);
    d.description = "simulated urban drives, sensor profile " + std::string(v.profile);
    for (int k = 0; k < v.train + v.test; ++k) {
      dataset_sequence s;
      s.split = k < v.train ? split::training : split::testing;
      s.spec.name = d.name + "-" + (k < v.train ? "train" : "test") + "-" +
                    std::to_string(k < v.train ? k : k - v.train);
      s.spec.seed = v.seed + static_cast<std::uint64_t>(k);
      s.spec.sensor = profile_by_name(v.profile);
      s.spec.drive.length_m = v.length_m;
      s.spec.drive.start_us = v.epoch_us + static_cast<std::int64_t>(k) * 86400LL * 1000000LL;
      if (v.length_m < 500.0) {
        s.spec.city.blocks_x = 2;
        s.spec.city.blocks_y = 2;
      }
      d.sequences.push_back(std::move(s));
    }
    return d;
  }
  std::string known;
  for (const auto& n : dataset_names()) known += (known.empty() ? "" : ", ") + n;
  throw input_error("dataset name",
                    "unknown simulated dataset '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace radar_extract::sim
