// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

#include <radar_extract/error.hpp>

namespace radar_extract {

/// @brief The values a real parameter accepts: an interval (each end open or closed) of finite
/// numbers, NaN only where the caller gives it a meaning (`nan_means`, e.g. "unset").
/// `max_reason` marks `max` as a limit of the implementation (memory, run time) rather than of
/// the quantity, so messages say it is an upper bound and why.
struct real_range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  std::string_view max_reason = {};
  std::string_view nan_means = {};
};

/// @brief The values a count (non-negative integer) parameter accepts: `[min, max]`;
/// `max_reason` as in real_range.
struct count_range {
  std::uint64_t min = 0;
  std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  std::string_view max_reason = {};
};

/// Any finite number.
inline constexpr real_range any_finite{};
/// Finite and > 0.
inline constexpr real_range positive{.min = 0.0, .min_open = true};
/// Finite and >= 0.
inline constexpr real_range non_negative{.min = 0.0};
/// Metres from 0 up to a sanity bound far beyond any radar's range (what exceeds it is a typo;
/// messages say the bound is one).
inline constexpr real_range metres_range{
    .min = 0.0, .max = 1e5, .max_reason = "a sanity bound, far beyond any radar's range"};
/// As metres_range, but > 0.
inline constexpr real_range positive_metres{
    .min = 0.0,
    .max = 1e5,
    .min_open = true,
    .max_reason = "a sanity bound, far beyond any radar's range"};
/// Any count that fits in 64 bits.
inline constexpr count_range any_count{};

namespace detail {

/// Shortest text that reads back as `v` (for the bounds in messages).
[[nodiscard]] inline std::string number_text(double v) {
  std::array<char, 64> buf{};
  // Plain digits for everyday magnitudes (100000, 0.0432), exponents beyond them.
  const double m = std::abs(v);
  const auto format = m == 0.0 || (m >= 1e-4 && m < 1e15) ? std::chars_format::fixed
                                                          : std::chars_format::scientific;
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v, format);
  return {buf.data(), r.ptr};
}

[[nodiscard]] inline std::string quoted(std::string_view text) {
  return "'" + std::string(text) + "'";
}

}  // namespace detail

/// Describes a range for messages: "> 0", "in [0, 1]", "any finite number", ...
[[nodiscard]] inline std::string describe(const real_range& r) {
  const bool has_min = std::isfinite(r.min), has_max = std::isfinite(r.max);
  std::string s;
  if (has_min && has_max)
    s = std::string("a number in ") + (r.min_open ? "(" : "[") + detail::number_text(r.min) + ", " +
        detail::number_text(r.max) + (r.max_open ? ")" : "]");
  else if (has_min)
    s = std::string("a number ") + (r.min_open ? "> " : ">= ") + detail::number_text(r.min);
  else if (has_max)
    s = std::string("a number ") + (r.max_open ? "< " : "<= ") + detail::number_text(r.max);
  else
    s = "any finite number";
  if (!r.nan_means.empty()) s += ", or nan (" + std::string(r.nan_means) + ")";
  if (!r.max_reason.empty())
    s += "; the upper bound " + detail::number_text(r.max) +
         " is a limit: " + std::string(r.max_reason);
  return s;
}

/// Describes a count range for messages: "an integer in [1, 1000]", ...
[[nodiscard]] inline std::string describe(const count_range& r) {
  std::string s;
  if (r.max == std::numeric_limits<std::uint64_t>::max())
    s = "an integer >= " + std::to_string(r.min);
  else
    s = "an integer in [" + std::to_string(r.min) + ", " + std::to_string(r.max) + "]";
  if (!r.max_reason.empty())
    s += "; the upper bound " + std::to_string(r.max) + " is a limit: " + std::string(r.max_reason);
  return s;
}

/// True if `v` is in `r` (NaN only when `r` gives it a meaning).
[[nodiscard]] inline bool contains(const real_range& r, double v) {
  if (std::isnan(v)) return !r.nan_means.empty();
  if (!std::isfinite(v)) return false;
  const bool above_min = r.min_open ? v > r.min : v >= r.min;
  const bool below_max = r.max_open ? v < r.max : v <= r.max;
  return above_min && below_max;
}

/// @brief Checks a number that arrived already parsed (JSON, a struct field) against `r`,
/// with the same messages as parse_real.
/// @throws input_error naming `where`.
inline double check_real(double v, const std::string& where, const real_range& r) {
  if (contains(r, v)) return v;
  const std::string text = detail::number_text(v);
  if (!r.max_reason.empty() && std::isfinite(v) && v > r.max)
    throw input_error(where, detail::quoted(text) + " is above the upper bound " +
                                 detail::number_text(r.max) + " (" + std::string(r.max_reason) +
                                 ")");
  throw input_error(where,
                    detail::quoted(text) + " is out of range (allowed: " + describe(r) + ")");
}

/// @brief Reads a real number: the whole of `text` must be one number (no spaces, units or
/// trailing text; "nan" and "inf" are read but refused unless `r` allows them), within `r`.
/// @throws input_error naming `where`, quoting the text and stating the allowed values.
[[nodiscard]] inline double parse_real(std::string_view text, const std::string& where,
                                       const real_range& r = any_finite) {
  const std::string allowed = " (allowed: " + describe(r) + ")";
  if (text.empty()) throw input_error(where, "empty value; expected " + describe(r));
  double v = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  // from_chars takes no leading '+'; accept it, as strtod and people do.
  if (*first == '+' && text.size() > 1 && first[1] != '-' && first[1] != '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range)
    throw input_error(where,
                      detail::quoted(text) + " is too large or too small for a double" + allowed);
  if (ec != std::errc() || ptr == first)
    throw input_error(where, detail::quoted(text) + " is not a number" + allowed);
  if (ptr != last)
    throw input_error(
        where, detail::quoted(text) + " is not a number: unexpected " +
                   detail::quoted(std::string_view(ptr, static_cast<std::size_t>(last - ptr))) +
                   " after " +
                   detail::quoted(
                       std::string_view(text.data(), static_cast<std::size_t>(ptr - text.data()))) +
                   allowed);
  if (!contains(r, v)) {
    if (!r.max_reason.empty() && std::isfinite(v) && v > r.max)
      throw input_error(where, detail::quoted(text) + " is above the upper bound " +
                                   detail::number_text(r.max) + " (" + std::string(r.max_reason) +
                                   ")");
    throw input_error(where, detail::quoted(text) + " is out of range" + allowed);
  }
  return v;
}

/// @brief Reads a count: decimal digits only (no sign, no exponent, no trailing text), within
/// `r`. A negative value is refused as negative (it never wraps to a huge count).
/// @throws input_error naming `where`, quoting the text and stating the allowed values.
[[nodiscard]] inline std::uint64_t parse_count(std::string_view text, const std::string& where,
                                               const count_range& r = any_count) {
  const std::string allowed = " (allowed: " + describe(r) + ")";
  if (text.empty()) throw input_error(where, "empty value; expected " + describe(r));
  if (text.front() == '-')
    throw input_error(where, detail::quoted(text) + " is negative" + allowed);
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (*first == '+' && text.size() > 1) ++first;
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v, 10);
  if (ec == std::errc::result_out_of_range)
    throw input_error(where, detail::quoted(text) + " is too large" + allowed);
  if (ec != std::errc() || ptr != last)
    throw input_error(where, detail::quoted(text) + " is not a whole number" + allowed);
  if (v > r.max && !r.max_reason.empty())
    throw input_error(where, detail::quoted(text) + " is above the upper bound " +
                                 std::to_string(r.max) + " (" + std::string(r.max_reason) + ")");
  if (v < r.min || v > r.max)
    throw input_error(where, detail::quoted(text) + " is out of range" + allowed);
  return v;
}

/// The largest value of an `int` field, for count ranges of such fields.
inline constexpr std::uint64_t int_max =
    static_cast<std::uint64_t>(std::numeric_limits<int>::max());

/// @brief Reads a boolean: true|false|1|0|on|off|yes|no (the one grammar of every program and
/// parameter table).
/// @throws input_error naming `where`.
[[nodiscard]] inline bool parse_bool(std::string_view text, const std::string& where) {
  if (text == "true" || text == "1" || text == "on" || text == "yes") return true;
  if (text == "false" || text == "0" || text == "off" || text == "no") return false;
  throw input_error(where, detail::quoted(text) +
                               " is not a boolean (allowed: true, false, 1, 0, on, off, yes, no)");
}

}  // namespace radar_extract
