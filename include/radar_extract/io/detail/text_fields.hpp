// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Line and field parsing shared by the CSV / text pose readers: every error names the
// file, the line number and the field.

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include <radar_extract/error.hpp>

namespace radar_extract::io::detail {

/// Reads lines from a stream, counting them and stripping a trailing '\r'.
class line_reader {
 public:
  line_reader(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {}

  /// Next line (false at the end). Lines are numbered from 1.
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++line_number_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  [[nodiscard]] std::size_t line_number() const noexcept { return line_number_; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  /// `file:line` of the current line.
  [[nodiscard]] std::string where() const { return file_line(name_, line_number_); }

 private:
  std::istream& in_;
  std::string name_;
  std::size_t line_number_ = 0;
};

/// True if the line holds only spaces and tabs.
[[nodiscard]] inline bool is_blank(std::string_view line) noexcept {
  return line.find_first_not_of(" \t") == std::string_view::npos;
}

[[nodiscard]] inline std::string_view trim(std::string_view s) noexcept {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

/// Splits on one delimiter character, trimming spaces around each field.
inline void split_delimited(std::string_view line, char delimiter,
                            std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t start = 0;
  while (true) {
    const auto pos = line.find(delimiter, start);
    fields.push_back(trim(line.substr(start, pos == std::string_view::npos ? pos : pos - start)));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
}

/// Splits on runs of spaces and tabs.
inline void split_whitespace(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    fields.push_back(line.substr(start, i - start));
  }
}

/// Shortens a field for an error message.
[[nodiscard]] inline std::string quoted(std::string_view field) {
  constexpr std::size_t max_len = 40;
  std::string s(field.substr(0, max_len));
  if (field.size() > max_len) s += "...";
  return "'" + s + "'";
}

/// Parses a finite double; throws naming `where` and the field.
[[nodiscard]] inline double parse_double(std::string_view field, const std::string& where,
                                         std::string_view field_name) {
  if (field.empty())
    throw input_error(where, "field '" + std::string(field_name) + "' is missing (empty)");
  // from_chars does not take a leading '+'.
  if (field.front() == '+') field.remove_prefix(1);
  double value = 0.0;
  const char* first = field.data();
  const char* last = first + field.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc{} || ptr != last || !std::isfinite(value)) {
    throw input_error(
        where, "field '" + std::string(field_name) + "' is not a finite number: " + quoted(field));
  }
  return value;
}

/// Parses a decimal int64; throws naming `where` and the field.
[[nodiscard]] inline std::int64_t parse_int64(std::string_view field, const std::string& where,
                                              std::string_view field_name) {
  if (field.empty())
    throw input_error(where, "field '" + std::string(field_name) + "' is missing (empty)");
  if (field.front() == '+') field.remove_prefix(1);
  std::int64_t value = 0;
  const char* first = field.data();
  const char* last = first + field.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc{} || ptr != last) {
    throw input_error(
        where, "field '" + std::string(field_name) + "' is not an integer: " + quoted(field));
  }
  return value;
}

/// Decimal seconds to microseconds. Plain decimals ("1574859771.744660272") are converted
/// exactly, digits beyond the sixth decimal truncated (as nanosecond stamps become
/// microsecond file names); exponent forms go through double, rounded to the nearest us.
[[nodiscard]] inline std::int64_t parse_seconds_to_us(std::string_view field,
                                                      const std::string& where,
                                                      std::string_view field_name = "timestamp") {
  const auto dot = field.find('.');
  const bool plain = field.find_first_of("eEnNiI") == std::string_view::npos && !field.empty() &&
                     field.front() != '-' && field.front() != '+';
  if (plain) {
    const std::string_view whole = field.substr(0, dot);
    const std::int64_t s = whole.empty() ? 0 : parse_int64(whole, where, field_name);
    std::int64_t frac = 0;
    if (dot != std::string_view::npos && dot + 1 < field.size()) {
      std::string_view digits = field.substr(dot + 1);
      for (const char c : digits) {
        if (c < '0' || c > '9') {
          throw input_error(
              where, "field '" + std::string(field_name) + "' is not a number: " + quoted(field));
        }
      }
      if (digits.size() > 6) digits = digits.substr(0, 6);
      frac = parse_int64(digits, where, field_name);
      for (std::size_t k = digits.size(); k < 6; ++k) frac *= 10;
    }
    constexpr std::int64_t limit = 9'000'000'000'000;  // seconds; keeps s * 1e6 in range
    if (s > limit)
      throw input_error(where, "field '" + std::string(field_name) + "' is out of range");
    return s * 1'000'000 + frac;
  }
  const double seconds = parse_double(field, where, field_name);
  if (std::abs(seconds) > 9.0e12)
    throw input_error(where, "field '" + std::string(field_name) + "' is out of range");
  return static_cast<std::int64_t>(std::llround(seconds * 1e6));
}

/// Throws unless the line has exactly `expected` fields.
inline void expect_fields(std::size_t got, std::size_t expected, const std::string& where) {
  if (got < expected) {
    throw input_error(where, "expected " + std::to_string(expected) + " fields, found " +
                                 std::to_string(got) + " (missing fields)");
  }
  if (got > expected) {
    throw input_error(
        where, "expected " + std::to_string(expected) + " fields, found " + std::to_string(got));
  }
}

/// Shortest text that reads back to the same double.
[[nodiscard]] inline std::string format_double(double v) {
  std::array<char, 64> buffer{};
  const auto [ptr, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
  (void)ec;  // 64 chars always suffice for a double
  return std::string(buffer.data(), ptr);
}

/// Opens a text file for reading, throwing input_error naming it.
[[nodiscard]] inline std::ifstream open_text(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw input_error(path.string(),
                      std::filesystem::exists(path, ec) ? "not a regular file" : "file not found");
  }
  std::ifstream in(path);
  if (!in) throw input_error(path.string(), "cannot open file");
  return in;
}

/// Opens a text file for writing, throwing input_error naming it.
[[nodiscard]] inline std::ofstream create_text(const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw input_error(path.string(), "cannot open file for writing");
  return out;
}

/// Throws if a write failed.
inline void check_written(const std::ostream& out, const std::string& name) {
  if (!out) throw input_error(name, "cannot write file");
}

/// Names of the 12 values of a row-major 3x4 pose, for error messages.
inline constexpr std::array<std::string_view, 12> pose_field_names = {
    "r00", "r01", "r02", "t0", "r10", "r11", "r12", "t1", "r20", "r21", "r22", "t2"};

/// A 3x4 row-major pose from 12 fields starting at `first`; the rotation must be
/// orthonormal with determinant +1 (to 1e-3).
[[nodiscard]] inline Eigen::Isometry3d parse_pose_3x4(const std::vector<std::string_view>& fields,
                                                      std::size_t first, const std::string& where) {
  Eigen::Matrix<double, 3, 4> m;
  for (std::size_t k = 0; k < 12; ++k) {
    m(static_cast<Eigen::Index>(k / 4), static_cast<Eigen::Index>(k % 4)) =
        parse_double(fields[first + k], where, pose_field_names[k]);
  }
  const Eigen::Matrix3d r = m.leftCols<3>();
  const double ortho = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (ortho > 1e-3 || r.determinant() < 0.0)
    throw input_error(where, "the 3x3 block is not a rotation matrix");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = m.col(3);
  return t;
}

/// Writes the 12 row-major values of a pose separated by `sep`.
inline void write_pose_3x4(std::ostream& out, const Eigen::Isometry3d& t, char sep) {
  const Eigen::Matrix4d m = t.matrix();
  for (Eigen::Index r = 0; r < 3; ++r) {
    for (Eigen::Index c = 0; c < 4; ++c) {
      if (r != 0 || c != 0) out << sep;
      out << format_double(m(r, c));
    }
  }
}

}  // namespace radar_extract::io::detail
