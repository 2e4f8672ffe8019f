// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <radar_extract/error.hpp>

namespace radar_extract::io {

/// A program argument naming a file: the option it came from (for messages) and the path.
struct named_path {
  std::string option;
  std::filesystem::path path;
};

namespace detail {

/// The absolute path with symbolic links and `..` resolved as far as it exists.
[[nodiscard]] inline std::filesystem::path resolved(const std::filesystem::path& p) {
  std::error_code ec;
  auto r = std::filesystem::weakly_canonical(std::filesystem::absolute(p, ec), ec);
  return ec ? std::filesystem::absolute(p).lexically_normal() : r;
}

[[nodiscard]] inline bool same_file(const std::filesystem::path& a,
                                    const std::filesystem::path& b) {
  std::error_code ec;
  if (std::filesystem::equivalent(a, b, ec) && !ec) return true;  // also hard links
  return resolved(a) == resolved(b);
}

[[nodiscard]] inline bool inside(const std::filesystem::path& file,
                                 const std::filesystem::path& folder) {
  const auto f = resolved(file);
  const auto d = resolved(folder);
  auto fi = f.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++fi) {
    if (di->empty()) continue;  // a trailing separator
    if (fi == f.end() || *fi != *di) return false;
  }
  return true;
}

}  // namespace detail

/// @brief Refuses, before any work, outputs that would overwrite what the program reads or
/// another of its outputs: an output naming an input file (or a hard link to it), an output
/// inside an input folder (a sequence folder is read as a whole), two outputs naming the same
/// file, and an output that is an existing folder. Empty paths are ignored (options not given).
/// Device outputs such as /dev/null may repeat (nothing is overwritten there).
/// @throws input_error naming both options and the path.
inline void check_output_paths(const std::vector<named_path>& inputs,
                               const std::vector<named_path>& outputs) {
  namespace fs = std::filesystem;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& out = outputs[i];
    if (out.path.empty()) continue;
    const std::string where = out.option + " " + out.path.string();
    std::error_code ec;
    const auto status = fs::status(out.path, ec);
    if (fs::is_directory(status)) throw input_error(where, "is a folder; expected a file name");
    const bool device = fs::exists(status) && !fs::is_regular_file(status);
    for (const auto& in : inputs) {
      if (in.path.empty()) continue;
      if (fs::is_directory(in.path, ec)) {
        if (detail::inside(out.path, in.path))
          throw input_error(where, "is inside the input folder " + in.path.string() + " (" +
                                       in.option + "); write outputs elsewhere");
      } else if (detail::same_file(out.path, in.path)) {
        throw input_error(where,
                          "is also the input " + in.option + "; refusing to overwrite an input");
      }
    }
    if (device) continue;
    for (std::size_t j = 0; j < i; ++j)
      if (!outputs[j].path.empty() && detail::same_file(out.path, outputs[j].path))
        throw input_error(
            where, "is also the output " + outputs[j].option + "; two outputs cannot share a file");
  }
}

}  // namespace radar_extract::io
