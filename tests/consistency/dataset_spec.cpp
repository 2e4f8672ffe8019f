// SPDX-License-Identifier: BSD-3-Clause
// One resolver for every program: the dataset spec forms, per-sequence resolution and preset,
// the io overrides for every recorded layout, RADIATE, and one sim sequence numbering.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include <radar_extract/eval/dataset_source.hpp>
#include <radar_extract/io/boreas_sequence.hpp>
#include <radar_extract/io/dataset_spec.hpp>

#include "support/data.hpp"

namespace io = radar_extract::io;
namespace eval = radar_extract::eval;
namespace sim = radar_extract::sim;
using radar_extract::input_error;
using radar_extract::polar_scan;

namespace {

std::filesystem::path fresh(const std::string& name) {
  const auto dir = radar_extract::test::output_dir() / "consistency" / name;
  std::filesystem::remove_all(dir);
  return dir;
}

/// A few 3360-bin frames stamped from `t0`, with the resolution the date implies.
void write_boreas_frames(const std::filesystem::path& dir, std::int64_t t0, std::size_t frames) {
  io::boreas_sequence_writer w(dir);
  for (std::size_t k = 0; k < frames; ++k) {
    const std::int64_t t = t0 + static_cast<std::int64_t>(k) * 250000;
    polar_scan<std::uint8_t> scan(8, io::boreas_bin_count, io::boreas_range_resolution(t0),
                                  io::boreas_range_offset);
    for (std::size_t a = 0; a < 8; ++a) {
      scan.timestamps_us()[a] = t + static_cast<std::int64_t>(a) * 1000;
      scan.at(a, 100 + 10 * a) = 200;
    }
    scan.set_timestamp_us(t);
    w.write_frame(scan.view(), io::boreas_pose_record::make_pose(2.0 * static_cast<double>(k), 0.0,
                                                                 0.0, 3.14159, 0.0, 0.0));
  }
}

}  // namespace

TEST_CASE("consistency: every dataset spec form parses, a typo lists the valid forms") {
  const auto o = io::parse_dataset_spec("oxford:/data/x");
  CHECK(o.kind == io::dataset_kind::oxford);
  CHECK(o.folder == std::filesystem::path("/data/x"));
  CHECK(io::parse_dataset_spec("boreas:B").kind == io::dataset_kind::boreas);
  CHECK(io::parse_dataset_spec("radiate:R").kind == io::dataset_kind::radiate);
  const auto s = io::parse_dataset_spec("sim-F2/sim-F2-test-1");
  CHECK(s.kind == io::dataset_kind::simulated);
  CHECK(s.name == "sim-F2");
  CHECK(s.sequence == "sim-F2-test-1");
  CHECK(io::parse_dataset_spec("sim-F1").sequence.empty());
  CHECK_THROWS_WITH_AS((void)io::parse_dataset_spec("oxfrd:DIR"),
                       doctest::Contains("unknown dataset kind 'oxfrd'; valid forms: oxford:DIR, "
                                         "boreas:DIR, radiate:DIR"),
                       input_error);
  CHECK_THROWS_WITH_AS((void)io::parse_dataset_spec("boreas:"), doctest::Contains("no folder"),
                       input_error);
  const auto dir = fresh("bare_folder");
  std::filesystem::create_directories(dir);
  CHECK_THROWS_WITH_AS((void)io::parse_dataset_spec(dir.string()),
                       doctest::Contains("needs its layout named"), input_error);
  CHECK_THROWS_WITH_AS((void)eval::open_dataset("sim-F3"), doctest::Contains("known: sim-F1"),
                       input_error);
  CHECK_THROWS_WITH_AS((void)eval::open_dataset("boreas:" + dir.string()),
                       doctest::Contains("holds no boreas sequence"), input_error);
}

TEST_CASE("consistency: a folder of F1 and F2 Boreas sequences resolves each on its own") {
  // Item 4: the preset and the resolution belong to each sequence, not to the last one.
  const auto root = fresh("mixed");
  write_boreas_frames(root / "a-f1", io::boreas_resolution_upgrade_us - 86400000000LL, 3);
  write_boreas_frames(root / "b-f2", io::boreas_resolution_upgrade_us + 86400000000LL, 3);
  const auto seqs = eval::open_dataset("boreas:" + root.string());
  REQUIRE(seqs.size() == 2);
  CHECK(seqs[0].name() == "a-f1");
  CHECK(seqs[0].range_resolution() == io::boreas_old_range_resolution);
  CHECK(seqs[0].preset() == "paper-F1");
  CHECK(seqs[1].range_resolution() == io::boreas_new_range_resolution);
  CHECK(seqs[1].preset() == "paper-F2");
  // A program that runs one sequence is told which there are.
  CHECK_THROWS_WITH_AS((void)eval::open_sequence(io::parse_dataset_spec("boreas:" + root.string())),
                       doctest::Contains("holds 2 sequences (a-f1, b-f2)"), input_error);
}

TEST_CASE("consistency: io overrides and the frame limit apply to boreas: as to oxford:") {
  // Item 6.
  const auto root = fresh("overrides");
  write_boreas_frames(root, io::boreas_resolution_upgrade_us + 1000000, 4);
  eval::dataset_options o;
  o.io.range_resolution = 0.05;
  o.io.range_offset = 0.1;
  o.io.max_frames = 2;
  auto seq = eval::open_sequence(io::parse_dataset_spec("boreas:" + root.string()), o);
  CHECK(seq.size() == 2);
  CHECK(seq.range_resolution() == 0.05);
  eval::source_frame f;
  std::size_t n = 0;
  while (seq.next(f)) {
    CHECK(f.scan.range_resolution() == 0.05);
    CHECK(f.scan.range_offset() == 0.1);
    REQUIRE(f.truth.has_value());
    ++n;
  }
  CHECK(n == 2);
  // Simulated sensors fix their range: an override is an error, not silently ignored.
  CHECK_THROWS_AS((void)eval::open_dataset("sim-F2-short", o), input_error);

  const auto oxford = radar_extract::test::data_dir("oxford_tiny");
  if (!oxford) return;
  auto ox = eval::open_sequence(io::parse_dataset_spec("oxford:" + oxford->string()), o);
  CHECK(ox.size() == 2);
  CHECK(ox.range_resolution() == 0.05);
}

TEST_CASE("consistency: one sim sequence numbering, names accepted, one default") {
  // Item 7: the index is into the full list (training first), as `simulate --list` prints.
  // Names and positions come from the dataset's own list, so the test follows its layout.
  const auto d = sim::dataset("sim-F2");
  const auto& seqs = d.sequences;
  std::size_t first_test = seqs.size(), testing = 0;
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    if (seqs[i].split != sim::split::testing) continue;
    ++testing;
    first_test = std::min(first_test, i);
  }
  REQUIRE(first_test > 0);  // at least one training sequence comes first
  REQUIRE(first_test + 1 < seqs.size());
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    CHECK(eval::sim_sequence_index(d, std::to_string(i)) == i);
    CHECK(eval::sim_sequence_index(d, seqs[i].spec.name) == i);
  }
  CHECK(eval::sim_default_sequence(d) == first_test);  // the first testing sequence
  const std::string listed = "0 " + seqs[0].spec.name + ", 1 " + seqs[1].spec.name;
  CHECK_THROWS_WITH_AS((void)eval::sim_sequence_index(d, std::to_string(seqs.size())),
                       doctest::Contains(listed.c_str()), input_error);
  const auto spec = io::parse_dataset_spec("sim-F2");
  CHECK(eval::open_sequence(spec).name() == seqs[first_test].spec.name);
  eval::dataset_options o;
  o.sequence = "0";
  CHECK(eval::open_sequence(spec, o).name() == seqs[0].spec.name);
  CHECK(eval::open_sequence(io::parse_dataset_spec("sim-F2/" + std::to_string(first_test + 1)))
            .name() == seqs[first_test + 1].spec.name);
  // Multi-sequence programs take the split (default testing) or everything.
  CHECK(eval::open_dataset(spec).size() == testing);
  o.sequence.clear();
  o.split.reset();
  CHECK(eval::open_dataset(spec, o).size() == seqs.size());
}

TEST_CASE("consistency: --preset auto follows the scans' layout, built in or on disk") {
  // Item 5: sim-oxford's scans are Oxford-layout (3768 bins): defaults, wherever they are read.
  CHECK(io::auto_preset(io::oxford_bin_count, io::oxford_range_resolution) == "defaults");
  CHECK(io::auto_preset(io::boreas_bin_count, 0.0596) == "paper-F1");
  CHECK(io::auto_preset(io::boreas_bin_count, 0.04381) == "paper-F2");
  CHECK(io::auto_preset(io::boreas_rt_bin_count, 0.04381) == "paper-F2");
  CHECK(io::auto_preset(576, io::radiate_range_resolution) == "defaults");
  eval::dataset_options one;
  one.io.max_frames = 1;
  for (const char* name : {"sim-oxford", "sim-F1-short", "sim-F2-short"}) {
    CAPTURE(name);
    auto built_in = eval::open_sequence(io::parse_dataset_spec(name), one);
    const auto dir = fresh(std::string("preset_") + name);
    {
      io::boreas_sequence_writer w(dir);
      eval::source_frame f;
      REQUIRE(built_in.next(f));
      w.write_frame(f.scan.view());
    }
    const auto on_disk = eval::open_sequence(io::parse_dataset_spec("boreas:" + dir.string()));
    CHECK(on_disk.range_resolution() == built_in.range_resolution());
    CHECK(on_disk.preset() == built_in.preset());
  }
  CHECK(eval::open_sequence(io::parse_dataset_spec("sim-oxford"), one).preset() == "defaults");
}

TEST_CASE("consistency: radiate:DIR reads the real RADIATE folder with Navtech_Polar.txt times") {
  // Item 11.
  const auto dir = radar_extract::test::data_dir("radiate_tiny");
  if (!dir) return;
  auto seq = eval::open_sequence(io::parse_dataset_spec("radiate:" + dir->string()));
  CHECK(seq.size() == 18);
  CHECK(seq.bin_count() == 576);
  CHECK(seq.range_resolution() == doctest::Approx(0.173611).epsilon(1e-6));
  CHECK(seq.preset() == "defaults");
  CHECK(seq.period_s() == doctest::Approx(0.25).epsilon(0.1));
  eval::source_frame f;
  REQUIRE(seq.next(f));
  CHECK(f.scan.azimuth_count() == 400);
  CHECK(f.scan.timestamp_us() == 1574859771744660);  // `Frame: 000001 Time: 1574859771.744660272`
  CHECK_FALSE(f.truth.has_value());
  // The parent folder holds it as a sub-folder sequence.
  const auto parent = eval::open_dataset("radiate:" + dir->parent_path().string());
  CHECK(parent.size() == 1);
}
