// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <radar_extract/error.hpp>

namespace radar_extract::eval {

/// @brief A program's command-line arguments kept in a file, one per line, so a later run
/// (an array task, a merge) repeats exactly the same study. Arguments holding a newline are
/// refused (they could not be read back).
struct argument_file {
  static void save(const std::filesystem::path& file, const std::vector<std::string>& args) {
    std::string text = "# radar_extract arguments v1\n";
    for (const auto& a : args) {
      if (a.find('\n') != std::string::npos)
        throw input_error("argument '" + a + "'", "holds a newline; cannot be saved");
      text += a + "\n";
    }
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw input_error(file.string(), "cannot write");
  }
  [[nodiscard]] static std::vector<std::string> load(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw input_error(file.string(), "cannot open (not a folder prepared by --slurm?)");
    std::string line;
    if (!std::getline(in, line) || line != "# radar_extract arguments v1")
      throw input_error(file.string() + ":1", "expected '# radar_extract arguments v1'");
    std::vector<std::string> args;
    while (std::getline(in, line)) args.push_back(line);
    return args;
  }
};

}  // namespace radar_extract::eval
