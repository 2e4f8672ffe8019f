// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/parse_value.hpp>

namespace radar_extract {

/// @brief One text parameter of a configurable type X: its name, a help line, the values it
/// accepts, how to set it from text and show it, and how to check a value already in X (set
/// in code). The one description behind the extractor registry, the odometry settings, the
/// programs' `--param` and the Python keywords: every reader uses parse_value.hpp's grammar.
template <class X>
struct parameter {
  std::string name;
  std::string help;
  std::string allowed;  ///< the values it accepts, for help texts ("a number > 0", ...)
  /// Parses `text` into x (grammar and range); throws input_error naming `where`.
  std::function<void(X&, std::string_view text, const std::string& where)> set;
  /// The value in x as text (reads back to the same value).
  std::function<std::string(const X&)> get;
  /// Checks the value in x against the same range; throws input_error naming `where`. Empty
  /// where every value of the field's type is valid (booleans, choices).
  std::function<void(const X&, const std::string& where)> check;
};

/// A table of parameters, in the order help texts list them.
template <class X>
using parameter_table = std::vector<parameter<X>>;

namespace detail {

/// Shortest decimal text that reads back as `v` (for `get`).
[[nodiscard]] inline std::string value_text(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

}  // namespace detail

/// A real parameter bound to `member`, within `range`.
template <class X>
[[nodiscard]] parameter<X> real_parameter(std::string name, std::string help, double X::*member,
                                          real_range range = any_finite) {
  return {std::move(name),
          std::move(help),
          describe(range),
          [member, range](X& x, std::string_view v, const std::string& at) {
            x.*member = parse_real(v, at, range);
          },
          [member](const X& x) { return detail::value_text(x.*member); },
          [member, range](const X& x, const std::string& at) {
            (void)check_real(x.*member, at, range);
          }};
}

/// A whole-number parameter bound to an unsigned or int `member`, within `range` (an int
/// field's range never exceeds what an int holds).
template <class X, class I>
  requires std::is_integral_v<I> &&(!std::is_same_v<I, bool>)
      [[nodiscard]] parameter<X> count_parameter(std::string name, std::string help, I X::*member,
                                                 count_range range = any_count) {
    if (range.max > static_cast<std::uint64_t>(std::numeric_limits<I>::max()))
      range.max = static_cast<std::uint64_t>(std::numeric_limits<I>::max());
    return {std::move(name),
            std::move(help),
            describe(range),
            [member, range](X& x, std::string_view v, const std::string& at) {
              x.*member = static_cast<I>(parse_count(v, at, range));
            },
            [member](const X& x) { return std::to_string(x.*member); },
            [member, range](const X& x, const std::string& at) {
              const I v = x.*member;
              bool negative = false;
              if constexpr (std::is_signed_v<I>) negative = v < 0;
              if (negative || static_cast<std::uint64_t>(v) < range.min ||
                  static_cast<std::uint64_t>(v) > range.max)
                throw input_error(at, detail::quoted(std::to_string(v)) +
                                          " is out of range (allowed: " + describe(range) + ")");
            }};
  }

  /// The text every boolean parameter accepts (parse_bool), for help texts.
  inline constexpr std::string_view boolean_values = "true|false (also 1|0, on|off, yes|no)";

  /// A boolean parameter bound to `member` (parse_bool's grammar).
  template <class X>
  [[nodiscard]] parameter<X> flag_parameter(std::string name, std::string help, bool X::*member) {
    return {std::move(name),
            std::move(help),
            std::string(boolean_values),
            [member](X& x, std::string_view v, const std::string& at) {
              x.*member = parse_bool(v, at);
            },
            [member](const X& x) { return std::string(x.*member ? "true" : "false"); },
            {}};
  }

  /// @brief A parameter that takes one of named values of an enum `member` (`choices`: text,
  /// value; the first text of a value is the one shown).
  template <class X, class E>
  [[nodiscard]] parameter<X> choice_parameter(std::string name, std::string help, E X::*member,
                                              std::vector<std::pair<std::string, E>> choices) {
    std::string names;
    for (const auto& c : choices) names += (names.empty() ? "" : ", ") + c.first;
    return {std::move(name),
            std::move(help),
            "one of " + names,
            [member, choices, names](X& x, std::string_view v, const std::string& at) {
              for (const auto& c : choices)
                if (c.first == v) {
                  x.*member = c.second;
                  return;
                }
              throw input_error(at, "valid: " + names + " (not " + detail::quoted(v) + ")");
            },
            [member, choices](const X& x) {
              for (const auto& c : choices)
                if (c.second == x.*member) return c.first;
              return std::string("?");
            },
            {}};
  }

  /// @brief A real parameter over entries `indices` of an array `member` (e.g. the x and y
  /// sigmas of one `sigma_xy` key): setting writes each, showing reads the first, checking
  /// checks each against `range`.
  template <class X, std::size_t N>
  [[nodiscard]] parameter<X> array_parameter(std::string name, std::string help,
                                             std::array<double, N> X::*member,
                                             std::vector<std::size_t> indices,
                                             real_range range = any_finite) {
    return {
        std::move(name),
        std::move(help),
        describe(range),
        [member, indices, range](X& x, std::string_view v, const std::string& at) {
          const double value = parse_real(v, at, range);
          for (std::size_t i : indices) (x.*member)[i] = value;
        },
        [member, indices](const X& x) { return detail::value_text((x.*member)[indices.front()]); },
        [member, indices, range](const X& x, const std::string& at) {
          for (std::size_t i : indices) (void)check_real((x.*member)[i], at, range);
        }};
  }

  /// The same parameter of a member `group` of Y (a settings struct made of groups).
  template <class Y, class X>
  [[nodiscard]] parameter<Y> nested_parameter(parameter<X> p, X Y::*group) {
    parameter<Y> out{std::move(p.name), std::move(p.help), std::move(p.allowed), {}, {}, {}};
    out.set = [set = std::move(p.set), group](Y& y, std::string_view v, const std::string& at) {
      set(y.*group, v, at);
    };
    out.get = [get = std::move(p.get), group](const Y& y) { return get(y.*group); };
    if (p.check)
      out.check = [check = std::move(p.check), group](const Y& y, const std::string& at) {
        check(y.*group, at);
      };
    return out;
  }

  /// @brief A type that declares its own text parameters next to its fields, as
  /// `static parameter_table<X> parameters();` (the CFAR policies, the extractors). The
  /// registry and the composed detectors read only that declaration.
  template <class X>
  concept DeclaresParameters = requires {
    { X::parameters() } -> std::same_as<parameter_table<X>>;
  };

  /// @brief A parameter shown and set through accessors, for a value derived from fields (a
  /// window's width from its half width): `get(x) -> std::string`, `set(x, text, where)`.
  template <class X, class Get, class Set>
  [[nodiscard]] parameter<X> accessor_parameter(std::string name, std::string help,
                                                std::string allowed, Get get, Set set) {
    return {std::move(name), std::move(help), std::move(allowed),
            std::move(set),  std::move(get),  {}};
  }

  /// Appends `table` (of the member `group` of Y) to `out`.
  template <class Y, class X>
  void append_parameters(parameter_table<Y>& out, const parameter_table<X>& table, X Y::*group) {
    for (const auto& p : table) out.push_back(nested_parameter(p, group));
  }

  /// Appends the parameters the type of the member `group` of Y declares (none when it
  /// declares none).
  template <class Y, class X>
  void append_declared_parameters(parameter_table<Y>& out, X Y::*group) {
    if constexpr (DeclaresParameters<X>) append_parameters(out, X::parameters(), group);
  }

  /// The parameter called `name`, or nullptr.
  template <class X>
  [[nodiscard]] const parameter<X>* find_parameter(const parameter_table<X>& table,
                                                   std::string_view name) {
    for (const auto& p : table)
      if (p.name == name) return &p;
    return nullptr;
  }

  /// The names of `table`, in order.
  template <class X>
  [[nodiscard]] std::vector<std::string> parameter_names(const parameter_table<X>& table) {
    std::vector<std::string> names;
    names.reserve(table.size());
    for (const auto& p : table) names.push_back(p.name);
    return names;
  }

  /// @brief Sets parameter `key` of x from `value`; throws input_error naming `where`, listing
  /// the valid names for an unknown key.
  template <class X>
  void set_parameter(const parameter_table<X>& table, X& x, std::string_view key,
                     std::string_view value, const std::string& where) {
    const parameter<X>* p = find_parameter(table, key);
    if (p == nullptr) {
      std::string names;
      for (const auto& q : table) names += (names.empty() ? "" : ", ") + q.name;
      throw input_error(where, "unknown; valid: " + names);
    }
    p->set(x, value, where);
  }

  /// Checks every parameter's value in x; the first bad one throws input_error naming
  /// `prefix` + its name.
  template <class X>
  void check_parameters(const parameter_table<X>& table, const X& x, const std::string& prefix) {
    for (const auto& p : table)
      if (p.check) p.check(x, prefix + p.name);
  }

  /// A help text: one line per parameter, "  name  help (allowed; default: value)".
  template <class X>
  [[nodiscard]] std::string parameter_help(const parameter_table<X>& table, const X& defaults,
                                           std::string_view prefix = "") {
    std::size_t width = 0;
    for (const auto& p : table) width = std::max(width, prefix.size() + p.name.size());
    std::string out;
    for (const auto& p : table) {
      const std::string name = std::string(prefix) + p.name;
      out += "  " + name + std::string(width - name.size() + 2, ' ') + p.help + " (" + p.allowed +
             "; default: " + p.get(defaults) + ")\n";
    }
    return out;
  }

}  // namespace radar_extract
