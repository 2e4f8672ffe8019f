// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Minimal readers for the reference files the eval tests use (KITTI pose rows, devkit error
// rows). Kept test-local so the eval tests do not depend on the io layer's readers.

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace radar_extract::test {

/// KITTI pose file: 12 values a line (row-major 3x4 T_world_cam), as 4x4 matrices.
inline std::vector<Eigen::Matrix4d> read_kitti_matrices(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<Eigen::Matrix4d> poses;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream ss(line);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) ss >> m(r, c);
    if (!ss) throw std::runtime_error("bad KITTI pose line in " + file.string());
    poses.push_back(m);
  }
  return poses;
}

/// One row of the devkit's errors/<seq>.txt.
struct devkit_row {
  std::size_t first_frame = 0;
  double r = 0, t = 0, len = 0, speed = 0;
};

inline std::vector<devkit_row> read_devkit_rows(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<devkit_row> rows;
  devkit_row row;
  while (in >> row.first_frame >> row.r >> row.t >> row.len >> row.speed) rows.push_back(row);
  return rows;
}

/// The two numbers of the devkit's stats.txt ("Average Translation Error: X %" ...).
inline std::vector<double> read_devkit_stats(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<double> v;
  std::string word;
  while (in >> word) {
    try {
      std::size_t used = 0;
      const double x = std::stod(word, &used);
      if (used == word.size()) v.push_back(x);
    } catch (const std::exception&) {
    }
  }
  return v;
}

}  // namespace radar_extract::test
