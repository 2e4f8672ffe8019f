// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <doctest/doctest.h>

namespace radar_extract::test {

/// The shared real-data folder: $RADAR_EXTRACT_DATA, else ../shared/data beside the checkout.
inline std::filesystem::path data_root() {
  if (const char* env = std::getenv("RADAR_EXTRACT_DATA"); env != nullptr && *env != '\0')
    return env;
  return RADAR_EXTRACT_DEFAULT_DATA_DIR;
}

/// `data_root()/sub` if it exists; otherwise reports the skip and returns nothing.
/// Use: `const auto dir = test::data_dir("oxford_tiny"); if (!dir) return;`
inline std::optional<std::filesystem::path> data_dir(const std::string& sub) {
  const auto dir = data_root() / sub;
  if (std::filesystem::is_directory(dir)) return dir;
  MESSAGE("SKIPPED: real data not found at "
          << dir.string() << " (set RADAR_EXTRACT_DATA to the shared data folder)");
  return std::nullopt;
}

/// A folder for files the tests write (images to look at, temporary files).
inline std::filesystem::path output_dir() {
  std::filesystem::path dir = RADAR_EXTRACT_TEST_OUTPUT_DIR;
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace radar_extract::test
