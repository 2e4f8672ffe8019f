// SPDX-License-Identifier: BSD-3-Clause
// Instructions per scan of one extractor row, for callgrind: the scans are read and the row run
// once on each outside the measurement, then the row runs once more on each scan with
// instrumentation on. Instruction counts do not depend on the machine's load, which the times of
// a shared VM do. Run as
//   valgrind --tool=callgrind --instr-atstart=no instructions_per_scan NAME PRESET FIDELITY [N]
// (scripts/run-benchmarks.sh does, for the CFAR rows) and divide the total by the scans printed.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <valgrind/callgrind.h>

#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/io/navtech_png.hpp>

#include "support/data_files.hpp"

namespace rx = radar_extract;

int main(int argc, char** argv) {
  if (argc < 4) {
    fmt::print(stderr, "usage: instructions_per_scan NAME PRESET FIDELITY [SCANS]\n");
    return 2;
  }
  const std::size_t wanted = argc > 4 ? std::stoul(argv[4]) : 3;
  const auto dir = rx::test::data_root() / "oxford_tiny" / "radar";
  auto files = rx::test::sorted_png_files(dir);
  if (files.empty()) {
    fmt::print(stderr, "instructions_per_scan: no Oxford scans under {}\n", dir.string());
    return 1;
  }
  files.resize(std::min(files.size(), wanted));
  std::vector<rx::polar_scan<std::uint8_t>> scans;
  for (const auto& f : files) scans.push_back(rx::io::read_navtech_png(f));
  const auto x = rx::extractors::make_extractor(argv[1], argv[2], {{"fidelity", argv[3]}});
  std::size_t points = 0;
  for (const auto& s : scans) points += rx::extract(x, s.view()).size();  // warm, not counted
  CALLGRIND_START_INSTRUMENTATION;
  for (const auto& s : scans) points += rx::extract(x, s.view()).size();
  CALLGRIND_STOP_INSTRUMENTATION;
  fmt::print("scans={} points={}\n", scans.size(), points / 2);
  return 0;
}
