// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/extractors/fidelity.hpp>
#include <radar_extract/parameter.hpp>
#include <radar_extract/parse_value.hpp>

namespace radar_extract::extractors::detail {

/// "where" for a parameter in messages: `extractor.parameter`.
[[nodiscard]] inline std::string where(std::string_view extractor, std::string_view key) {
  return std::string(extractor) + "." + std::string(key);
}

// The registry's readers are the library's one strict grammar (radar_extract/parse_value.hpp).
[[nodiscard]] inline double parse_double(std::string_view text, const std::string& at,
                                         const real_range& range = any_finite) {
  return radar_extract::parse_real(text, at, range);
}

[[nodiscard]] inline std::size_t parse_count(std::string_view text, const std::string& at,
                                             const count_range& range = any_count) {
  return static_cast<std::size_t>(radar_extract::parse_count(text, at, range));
}

[[nodiscard]] inline bool parse_bool(std::string_view s, const std::string& at) {
  return radar_extract::parse_bool(s, at);
}

[[nodiscard]] inline fidelity parse_fidelity(std::string_view s, const std::string& at) {
  if (s == "paper") return fidelity::paper;
  if (s == "as_coded" || s == "as-coded") return fidelity::as_coded;
  throw input_error(at, "'" + std::string(s) + "' is not a fidelity (paper, as_coded)");
}

[[nodiscard]] inline std::string format_double(double v) {
  return radar_extract::detail::value_text(v);
}

/// One named parameter of an extractor type X (radar_extract/parameter.hpp).
template <class X>
using parameter = radar_extract::parameter<X>;

/// Ranges in metres and factors: far beyond any radar, so what exceeds them is a typo; the
/// message says they are upper bounds (the extractors' own checks stop below 1e6 or 1e9).
inline constexpr real_range metres_range{
    .min = 0.0, .max = 1e5, .max_reason = "a sanity bound, far beyond any radar's range"};
inline constexpr real_range positive_metres{
    .min = 0.0,
    .max = 1e5,
    .min_open = true,
    .max_reason = "a sanity bound, far beyond any radar's range"};

template <class X>
[[nodiscard]] parameter<X> mode(fidelity X::*member) {
  return {"fidelity",
          "paper or as_coded",
          "paper or as_coded",
          [member](X& x, std::string_view v, const std::string& at) {
            x.*member = parse_fidelity(v, at);
          },
          [member](const X& x) {
            return std::string(x.*member == fidelity::paper ? "paper" : "as_coded");
          },
          {}};
}
/// A parameter reached through accessor lambdas (nested members of the CFAR detectors).
template <class X, class Get, class Set>
[[nodiscard]] parameter<X> custom(std::string name, std::string help, Get get, Set set) {
  return {std::move(name), std::move(help), "", std::move(set), std::move(get), {}};
}

}  // namespace radar_extract::extractors::detail
