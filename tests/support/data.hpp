// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "support/data_files.hpp"

namespace radar_extract::test {

/// `data_root()/sub` if it exists; otherwise reports the skip and returns nothing.
/// Use: `const auto dir = test::data_dir("oxford_tiny"); if (!dir) return;`
inline std::optional<std::filesystem::path> data_dir(const std::string& sub) {
  const auto dir = data_root() / sub;
  if (std::filesystem::is_directory(dir)) return dir;
  MESSAGE("SKIPPED: real data not found at "
          << dir.string() << " (set RADAR_EXTRACT_DATA to the shared data folder)");
  return std::nullopt;
}

/// The 11 real Oxford scans of `oxford_tiny/radar`, sorted by time; empty (and the skip
/// reported) when the shared data is absent.
inline std::vector<std::filesystem::path> oxford_scan_files() {
  const auto dir = data_dir("oxford_tiny");
  return dir ? sorted_png_files(*dir / "radar") : std::vector<std::filesystem::path>{};
}

/// A folder for files the tests write (images to look at, temporary files).
inline std::filesystem::path output_dir() {
  std::filesystem::path dir = RADAR_EXTRACT_TEST_OUTPUT_DIR;
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace radar_extract::test
