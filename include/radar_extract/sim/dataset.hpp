// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/sim/sensor_profile.hpp>
#include <radar_extract/sim/sequence.hpp>
#include <radar_extract/sim/urban_generator.hpp>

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
/// - `sim-F1`, `sim-F2`: 2 training and 4 testing sequences with the F1 / F2 sensor profiles,
///   each a different drive: the dense city (training 0, testing 0, 1 km each: the historical
///   sequences, kept for the odometry targets) and Boreas-like suburbs in four seasons
///   (training 1: 1 km, spring; testing 1-3: 500 m each, summer, autumn, winter with snow
///   banks; sim-F2's with houses closer to the street, `close_set_suburban_parameters`).
///   Testing sequences 1-3 are shorter so that the 13-extractor study over all testing
///   sequences of both firmwares stays within its time budget (docs/simulator.md). F1
///   timestamps fall before the Boreas firmware upgrade (2021-09-21), F2 after, so readers
///   infer the right resolution from the time as for real Boreas data.
/// - `sim-F1-short`, `sim-F2-short`: 1 training + 1 testing sequence of about 150 m.
/// - `sim-oxford`: 1 testing sequence of about 1 km with the Oxford-like profile.
[[nodiscard]] inline dataset_info dataset(std::string_view name) {
  struct variant {
    std::string_view name;
    std::string_view profile;
    std::int64_t epoch_us;
    std::uint64_t seed;
    bool full;  ///< the 2 + 4 sequence layout (else 1 training + 1 testing, or 1 testing)
    double length_m;
    int train, test;
    bool close_set_suburbs;  ///< suburbs of `close_set_suburban_parameters` (sim-F2)
  };
  static constexpr variant variants[] = {
      {"sim-F1", "F1", 1620000000000000LL, 0xF1000, true, 1000.0, 2, 4, false},
      {"sim-F2", "F2", 1640000000000000LL, 0xF2000, true, 1000.0, 2, 4, true},
      {"sim-F1-short", "F1", 1620000000000000LL, 0xF1500, false, 150.0, 1, 1, false},
      {"sim-F2-short", "F2", 1640000000000000LL, 0xF2500, false, 150.0, 1, 1, false},
      {"sim-oxford", "oxford", 1547131046000000LL, 0x0F000, false, 1000.0, 0, 1, false},
  };
  // The full layout: (split, index in split, seed offset, length, suburban season or city).
  struct layout {
    sim::split split;
    int index;
    std::uint64_t seed_offset;
    double length_m;
    bool suburban;
    season when;
  };
  static constexpr layout full_layout[] = {
      {split::training, 0, 0, 1000.0, false, season::summer},
      {split::training, 1, 3, 1000.0, true, season::spring},
      {split::testing, 0, 1, 1000.0, false, season::summer},
      {split::testing, 1, 2, 500.0, true, season::summer},
      {split::testing, 2, 4, 500.0, true, season::autumn},
      {split::testing, 3, 5, 500.0, true, season::winter},
  };
  static constexpr std::string_view season_names[] = {"summer", "autumn", "winter", "spring"};
  for (const auto& v : variants) {
    if (v.name != name) continue;
    dataset_info d;
    d.name = std::string(v.name);
    d.description = "simulated drives, sensor profile " + std::string(v.profile);
    const auto make = [&](sim::split sp, int index, std::uint64_t k, double length_m) {
      dataset_sequence s;
      s.split = sp;
      s.spec.name =
          d.name + "-" + (sp == split::training ? "train" : "test") + "-" + std::to_string(index);
      s.spec.seed = v.seed + k;
      s.spec.sensor = profile_by_name(v.profile);
      s.spec.drive.length_m = length_m;
      s.spec.drive.start_us = v.epoch_us + static_cast<std::int64_t>(k) * 86400LL * 1000000LL;
      return s;
    };
    if (v.full) {
      for (const auto& l : full_layout) {
        auto s = make(l.split, l.index, l.seed_offset, l.length_m);
        if (l.suburban) {
          s.spec.city = v.close_set_suburbs ? close_set_suburban_parameters(l.when)
                                            : suburban_parameters(l.when);
          s.spec.name += "-" + std::string(season_names[static_cast<int>(l.when)]);
        }
        d.sequences.push_back(std::move(s));
      }
      return d;
    }
    for (int k = 0; k < v.train + v.test; ++k) {
      const bool training = k < v.train;
      auto s = make(training ? split::training : split::testing, training ? k : k - v.train,
                    static_cast<std::uint64_t>(k), v.length_m);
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
