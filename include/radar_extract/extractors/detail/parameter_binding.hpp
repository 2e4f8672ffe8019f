// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/extractors/fidelity.hpp>

namespace radar_extract::extractors::detail {

/// "where" for a parameter in messages: `extractor.parameter`.
[[nodiscard]] inline std::string where(std::string_view extractor, std::string_view key) {
  return std::string(extractor) + "." + std::string(key);
}

[[nodiscard]] inline double parse_double(std::string_view text, const std::string& at) {
  const std::string s(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v))
    throw input_error(at, "'" + s + "' is not a finite number");
  return v;
}

[[nodiscard]] inline std::size_t parse_count(std::string_view text, const std::string& at) {
  const std::string s(text);
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (s.empty() || s[0] == '-' || s[0] == '+' || end != s.c_str() + s.size() || errno == ERANGE)
    throw input_error(at, "'" + s + "' is not a non-negative integer");
  return static_cast<std::size_t>(v);
}

[[nodiscard]] inline bool parse_bool(std::string_view s, const std::string& at) {
  if (s == "true" || s == "1" || s == "on" || s == "yes") return true;
  if (s == "false" || s == "0" || s == "off" || s == "no") return false;
  throw input_error(at, "'" + std::string(s) + "' is not a boolean (true/false)");
}

[[nodiscard]] inline fidelity parse_fidelity(std::string_view s, const std::string& at) {
  if (s == "paper") return fidelity::paper;
  if (s == "as_coded" || s == "as-coded") return fidelity::as_coded;
  throw input_error(at, "'" + std::string(s) + "' is not a fidelity (paper, as_coded)");
}

[[nodiscard]] inline std::string format_double(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

/// @brief One named parameter of an extractor type X: how to set it from text and show it.
template <class X>
struct parameter {
  std::string name;
  std::string help;
  std::function<void(X&, std::string_view, const std::string&)> set;
  std::function<std::string(const X&)> get;
};

template <class X>
[[nodiscard]] parameter<X> real(std::string name, std::string help, double X::*member) {
  return {std::move(name), std::move(help),
          [member](X& x, std::string_view v, const std::string& at) {
            x.*member = parse_double(v, at);
          },
          [member](const X& x) { return format_double(x.*member); }};
}
template <class X>
[[nodiscard]] parameter<X> count(std::string name, std::string help, std::size_t X::*member) {
  return {
      std::move(name), std::move(help),
      [member](X& x, std::string_view v, const std::string& at) { x.*member = parse_count(v, at); },
      [member](const X& x) { return std::to_string(x.*member); }};
}
template <class X>
[[nodiscard]] parameter<X> flag(std::string name, std::string help, bool X::*member) {
  return {
      std::move(name), std::move(help),
      [member](X& x, std::string_view v, const std::string& at) { x.*member = parse_bool(v, at); },
      [member](const X& x) { return std::string(x.*member ? "true" : "false"); }};
}
template <class X>
[[nodiscard]] parameter<X> mode(fidelity X::*member) {
  return {"fidelity", "paper or as_coded",
          [member](X& x, std::string_view v, const std::string& at) {
            x.*member = parse_fidelity(v, at);
          },
          [member](const X& x) {
            return std::string(x.*member == fidelity::paper ? "paper" : "as_coded");
          }};
}
/// A parameter reached through accessor lambdas (nested members of the CFAR detectors).
template <class X, class Get, class Set>
[[nodiscard]] parameter<X> custom(std::string name, std::string help, Get get, Set set) {
  return {std::move(name), std::move(help), std::move(set), std::move(get)};
}

}  // namespace radar_extract::extractors::detail
