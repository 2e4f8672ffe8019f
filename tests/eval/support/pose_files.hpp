// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Readers for the devkit's reference outputs (error rows, stats), which are test data only;
// pose files go through the io layer.

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <radar_extract/io/kitti_poses.hpp>

namespace radar_extract::test {

/// KITTI pose file (through the io layer's reader) as 4x4 matrices.
inline std::vector<Eigen::Matrix4d> read_kitti_matrices(const std::filesystem::path& file) {
  std::vector<Eigen::Matrix4d> out;
  for (const auto& p : io::read_kitti_poses(file)) out.push_back(p.matrix());
  return out;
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
