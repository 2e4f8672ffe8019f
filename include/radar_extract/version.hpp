// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The version is parsed from these three lines by CMakeLists.txt.
#define RADAR_EXTRACT_VERSION_MAJOR 0
#define RADAR_EXTRACT_VERSION_MINOR 1
#define RADAR_EXTRACT_VERSION_PATCH 1

namespace radar_extract {
inline constexpr int version_major = RADAR_EXTRACT_VERSION_MAJOR;
inline constexpr int version_minor = RADAR_EXTRACT_VERSION_MINOR;
inline constexpr int version_patch = RADAR_EXTRACT_VERSION_PATCH;
}  // namespace radar_extract
