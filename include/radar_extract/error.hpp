// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace radar_extract {

/// @brief Thrown for bad input: a file, a field or a parameter the library cannot use.
/// The message always names where the problem is (file, line, field) and why.
class input_error : public std::runtime_error {
 public:
  /// @param where the file (and line, field) or parameter at fault; may be empty
  /// @param why   what is wrong with it
  input_error(std::string where, const std::string& why)
      : std::runtime_error(where.empty() ? why : where + ": " + why), where_(std::move(where)) {}

  /// The file, line or field the error is about.
  [[nodiscard]] const std::string& where() const noexcept { return where_; }

 private:
  std::string where_;
};

/// Formats `file:line` for error messages.
[[nodiscard]] inline std::string file_line(const std::string& file, std::size_t line) {
  return file + ":" + std::to_string(line);
}

}  // namespace radar_extract
