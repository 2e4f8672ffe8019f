// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace radar_extract::test {

/// The shared real-data folder: $RADAR_EXTRACT_DATA, else ../shared/data beside the checkout.
inline std::filesystem::path data_root() {
  if (const char* env = std::getenv("RADAR_EXTRACT_DATA"); env != nullptr && *env != '\0')
    return env;
  return RADAR_EXTRACT_DEFAULT_DATA_DIR;
}

/// The `.png` files directly in `dir`, sorted by name (= by time for Navtech sequences); empty
/// when `dir` is not a folder. Free of doctest, so the
/// benchmarks use this header too.
inline std::vector<std::filesystem::path> sorted_png_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".png") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace radar_extract::test
