// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <radar_extract/cfar/dataset.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/extractors/any_extractor.hpp>
#include <radar_extract/extractors/detail/parameter_binding.hpp>
#include <radar_extract/parameter.hpp>

namespace radar_extract::extractors {

/// Ordered `key = value` parameters, as given on a command line or read from JSON.
using parameter_map = std::vector<std::pair<std::string, std::string>>;

/// A named parameter of extractor type X (for `registry::add`): the one description of
/// radar_extract/parameter.hpp, made with its makers.
template <class X>
using parameter = radar_extract::parameter<X>;
using radar_extract::count_parameter;
using radar_extract::flag_parameter;
using radar_extract::real_parameter;

/// Preset names every registry entry accepts: the paper's Table I (as coded) for each dataset,
/// or the type's own defaults.
inline constexpr std::array<std::string_view, 3> preset_names{"paper-F1", "paper-F2", "defaults"};

/// Splits `key=value` strings; throws input_error naming the malformed one.
[[nodiscard]] inline parameter_map parse_key_values(const std::vector<std::string>& pairs) {
  parameter_map out;
  for (const auto& p : pairs) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0) throw input_error("--param " + p, "expected KEY=VALUE");
    out.emplace_back(p.substr(0, eq), p.substr(eq + 1));
  }
  return out;
}

/// Joins names for messages: "a, b, c".
[[nodiscard]] inline std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// @brief One creatable extractor: its name, a description, the parameters it takes and a
/// factory from (preset, parameters). Built by `registry::add<X>` or by hand.
struct registry_entry {
  std::string name;
  std::string description;
  std::vector<std::pair<std::string, std::string>> parameters;  ///< (name, help)
  /// Creates the extractor; throws input_error naming any bad preset or parameter.
  std::function<any_extractor(std::string_view preset, const parameter_map&)> make;
  /// The values every parameter takes for (preset, parameters), for listings.
  std::function<parameter_map(std::string_view preset, const parameter_map&)> resolve;
};

/// @brief Name-based factory over extractors: `registry::builtin()` holds the paper's 13
/// (`ca cago caso is vi os tm msca bfar kstrong cen2018 cen2019 cfear`); users `add` theirs.
class registry {
 public:
  /// The 13 extractors of "The Finer Points".
  [[nodiscard]] static const registry& builtin();

  /// Registers a type: `defaults` for the "defaults" preset, `presets(dataset)` for paper-F1/F2
  /// (may be empty: then those presets are rejected), and its parameters.
  template <class X>
  void add(std::string name, std::string description, X defaults,
           std::function<X(cfar::dataset)> presets, std::vector<parameter<X>> params);
  /// Registers a type that declares its parameters (DeclaresParameters): `X::parameters()`.
  template <DeclaresParameters X>
  void add(std::string name, std::string description, X defaults,
           std::function<X(cfar::dataset)> presets) {
    add<X>(std::move(name), std::move(description), std::move(defaults), std::move(presets),
           X::parameters());
  }
  /// Registers a hand-built entry.
  void add(registry_entry entry);

  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& e : entries_) n.push_back(e.name);
    return n;
  }
  /// The entry called `name`; throws input_error listing the valid names.
  [[nodiscard]] const registry_entry& entry(std::string_view name) const {
    for (const auto& e : entries_)
      if (e.name == name) return e;
    throw input_error("extractor '" + std::string(name) + "'",
                      "unknown; valid names: " + join_names(names()));
  }
  /// Creates `name` with `preset` ("" = defaults) and then `params` applied in order.
  [[nodiscard]] any_extractor make(std::string_view name, std::string_view preset = "",
                                   const parameter_map& params = {}) const {
    return entry(name).make(preset, params);
  }
  /// Every parameter's value for (name, preset, params).
  [[nodiscard]] parameter_map resolve(std::string_view name, std::string_view preset = "",
                                      const parameter_map& params = {}) const {
    return entry(name).resolve(preset, params);
  }

 private:
  std::vector<registry_entry> entries_;
};

/// Creates one of the built-in 13 (see registry::make).
[[nodiscard]] inline any_extractor make_extractor(std::string_view name,
                                                  std::string_view preset = "",
                                                  const parameter_map& params = {}) {
  return registry::builtin().make(name, preset, params);
}

inline void registry::add(registry_entry entry) {
  for (const auto& e : entries_)
    if (e.name == entry.name) throw input_error("registry", "duplicate name '" + entry.name + "'");
  entries_.push_back(std::move(entry));
}

template <class X>
void registry::add(std::string name, std::string description, X defaults,
                   std::function<X(cfar::dataset)> presets, std::vector<parameter<X>> params) {
  auto build = [name, defaults, presets, params](std::string_view preset,
                                                 const parameter_map& values) {
    X x = defaults;
    if (preset == "paper-F1" || preset == "paper-F2") {
      if (!presets) throw input_error(name + " --preset " + std::string(preset), "no such preset");
      x = presets(preset == "paper-F1" ? cfar::dataset::f1 : cfar::dataset::f2);
    } else if (!preset.empty() && preset != "defaults") {
      throw input_error("preset '" + std::string(preset) + "'",
                        "unknown; valid presets: paper-F1, paper-F2, defaults");
    }
    for (const auto& kv : values) {
      const std::string& key = kv.first;
      const std::string& value = kv.second;
      const parameter<X>* p = find_parameter(params, key);
      if (p == nullptr)
        throw input_error(detail::where(name, key), "unknown parameter; valid parameters of " +
                                                        name + ": " +
                                                        join_names(parameter_names(params)));
      p->set(x, value, detail::where(name, key));
    }
    try {
      if constexpr (requires { x.validate(); })
        x.validate();
      else if constexpr (requires { x.check(); })
        x.check();
    } catch (const input_error& e) {
      throw input_error(name, e.what());
    }
    return x;
  };
  registry_entry e;
  e.name = name;
  e.description = std::move(description);
  for (const auto& p : params) e.parameters.emplace_back(p.name, p.help);
  e.make = [build, name](std::string_view preset, const parameter_map& values) {
    return any_extractor(build(preset, values), name);
  };
  e.resolve = [build, params](std::string_view preset, const parameter_map& values) {
    const X x = build(preset, values);
    parameter_map out;
    for (const auto& p : params) out.emplace_back(p.name, p.get(x));
    return out;
  };
  add(std::move(e));
}

}  // namespace radar_extract::extractors

// The 13 built-in entries instantiate every extractor, the costliest part of this header.
// By default they come inline with it (header-only). A program with many translation units
// defines RADAR_EXTRACT_SEPARATE_BUILTIN_REGISTRY in all of them and compiles
// <radar_extract/extractors/builtin_registry.hpp> in exactly one (docs/extractors.md).
#ifdef RADAR_EXTRACT_SEPARATE_BUILTIN_REGISTRY
#define RADAR_EXTRACT_BUILTIN_REGISTRY_INLINE
#else
#define RADAR_EXTRACT_BUILTIN_REGISTRY_INLINE inline
#include <radar_extract/extractors/builtin_registry.hpp>
#endif
