// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <radar_extract/cfar/presets.hpp>
#include <radar_extract/cfar/variants.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/extractors/any_extractor.hpp>
#include <radar_extract/extractors/detail/parameter_binding.hpp>
#include <radar_extract/extractors/presets.hpp>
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

namespace detail {

/// Parameters every CFAR detector shares.
template <class D>
void add_cfar_common(std::vector<parameter<D>>& v) {
  v.push_back(custom<D>(
      "threshold", "scale factor T (IS: beta_I, VI: C_N)",
      [](const D& d) { return format_double(d.threshold.scale); },
      [](D& d, std::string_view s, const std::string& at) {
        d.threshold.scale = parse_double(s, at, positive);
      }));
  v.push_back(custom<D>(
      "guard", "guard cells per side", [](const D& d) { return std::to_string(d.window.guard); },
      [](D& d, std::string_view s, const std::string& at) {
        d.window.guard = parse_count(s, at);
      }));
  v.push_back(custom<D>(
      "cells", "reference cells per side (w2)",
      [](const D& d) { return std::to_string(d.window.cells); },
      [](D& d, std::string_view s, const std::string& at) {
        d.window.cells = parse_count(s, at);
      }));
  v.push_back(custom<D>(
      "width", "the authors' window width (cells = width/2; even widths grow by one)",
      [](const D& d) { return std::to_string(2 * d.window.cells + 1); },
      [](D& d, std::string_view s, const std::string& at) {
        d.window.cells = parse_count(s, at) / 2;
      }));
  v.push_back(custom<D>(
      "min_range", "closest range tested (m)",
      [](const D& d) { return format_double(d.gate.min_range_m); },
      [](D& d, std::string_view s, const std::string& at) {
        d.gate.min_range_m = parse_double(s, at, metres_range);
      }));
  v.push_back(custom<D>(
      "max_range", "farthest range tested (m)",
      [](const D& d) { return format_double(d.gate.max_range_m); },
      [](D& d, std::string_view s, const std::string& at) {
        d.gate.max_range_m = parse_double(s, at, metres_range);
      }));
  v.push_back(mode<D>(&D::mode));
}

template <class D>
std::vector<parameter<D>> cfar_parameters() {
  std::vector<parameter<D>> v;
  add_cfar_common(v);
  return v;
}

/// A parameter of the detector's estimator: `field` is a pointer to its member.
template <class D, class E, class T>
parameter<D> estimator_field(std::string name, std::string help, T E::*field) {
  using estimator = std::remove_cvref_t<decltype(std::declval<D&>().estimator)>;
  static_assert(std::is_same_v<estimator, E>, "field of the detector's own estimator");
  const auto make = [&]() -> parameter<E> {
    if constexpr (std::is_same_v<T, bool>)
      return flag_parameter<E>(std::move(name), std::move(help), field);
    else if constexpr (std::is_same_v<T, double>)
      return real_parameter<E>(std::move(name), std::move(help), field);
    else
      return count_parameter<E>(std::move(name), std::move(help), field);
  };
  return nested_parameter<D, E>(make(), &D::estimator);
}

template <class X>
void add_range(std::vector<parameter<X>>& v) {
  v.push_back(
      real_parameter<X>("min_range", "closest range tested (m)", &X::min_range_m, metres_range));
  v.push_back(
      real_parameter<X>("max_range", "farthest range tested (m)", &X::max_range_m, metres_range));
  v.push_back(mode<X>(&X::mode));
}

}  // namespace detail

inline const registry& registry::builtin() {
  static const registry reg = [] {
    namespace p = cfar::presets;
    using cfar::dataset;
    registry r;
    r.add<cfar::ca_cfar>("ca", "CA-CFAR: Z = mean of both halves", {}, p::ca,
                         detail::cfar_parameters<cfar::ca_cfar>());
    r.add<cfar::cago_cfar>("cago", "CAGO-CFAR: Z = larger half mean", {}, p::cago,
                           detail::cfar_parameters<cfar::cago_cfar>());
    r.add<cfar::caso_cfar>("caso", "CASO-CFAR: Z = smaller half mean", {}, p::caso,
                           detail::cfar_parameters<cfar::caso_cfar>());
    {
      using D = cfar::is_cfar;
      using E = cfar::interference_switching;
      auto v = detail::cfar_parameters<D>();
      v.push_back(detail::estimator_field<D>("alpha", "alpha_I: cells below alpha*CUT are clutter",
                                             &E::alpha));
      v.push_back(
          detail::estimator_field<D>("n_ti", "as coded: bound on clutter cells (N_TI)", &E::n_ti));
      v.push_back(detail::estimator_field<D>(
          "interferers", "paper: bound I on interferers per half", &E::interferers));
      v.push_back(detail::estimator_field<D>(
          "literal",
          "paper: true = the text's means word for word, false = the code's half-window sums "
          "(Table I's scale)",
          &E::literal));
      r.add<D>("is",
               "IS-CFAR (interference switching); threshold is beta_I. Paper fidelity with the "
               "paper presets: the text's switch on I with the code's sums (literal=false), "
               "which reproduces Table I's point counts; literal=true reads the text's means "
               "word for word (~5x the points at F2)",
               {}, p::is, std::move(v));
    }
    {
      using D = cfar::vi_cfar;
      using E = cfar::variability_index;
      auto v = detail::cfar_parameters<D>();
      v.push_back(detail::estimator_field<D>("k_vi", "variability threshold V (K_VI)", &E::k_vi));
      v.push_back(detail::estimator_field<D>("k_mr", "mean-ratio threshold R (K_MR)", &E::k_mr));
      r.add<D>("vi", "VI-CFAR (variability index); threshold is C_N", {}, p::vi, std::move(v));
    }
    {
      using D = cfar::os_cfar;
      auto v = detail::cfar_parameters<D>();
      v.push_back(detail::estimator_field<D>("k", "order statistic (0-based as coded)",
                                             &cfar::order_statistic::k));
      r.add<D>("os",
               "OS-CFAR: Z = k-th smallest reference cell (as coded, cells at the threshold "
               "decided with the authors' float powers)",
               {}, p::os, std::move(v));
    }
    {
      using D = cfar::tm_cfar;
      using E = cfar::trimmed_mean;
      auto v = detail::cfar_parameters<D>();
      v.push_back(detail::estimator_field<D>(
          "n1", "cells trimmed from the bottom (as coded also the top)", &E::n1));
      v.push_back(
          detail::estimator_field<D>("n2", "cells trimmed from the top (paper only)", &E::n2));
      r.add<D>("tm", "TM-CFAR: Z = trimmed mean of the sorted window", {}, p::tm, std::move(v));
    }
    {
      using D = cfar::msca_cfar;
      auto v = detail::cfar_parameters<D>();
      v.push_back(detail::estimator_field<D>("m", "sub-reference window size M",
                                             &cfar::minimum_selected::m));
      r.add<D>("msca", "MSCA-CFAR: minimum-selected cell averaging", {}, p::msca, std::move(v));
    }
    {
      using D = cfar::bfar;
      auto v = detail::cfar_parameters<D>();
      v.push_back(detail::custom<D>(
          "offset_db", "static offset b in dB (S = T*Z + b)",
          [](const D& d) { return detail::format_double(d.threshold.offset_db); },
          [](D& d, std::string_view s, const std::string& at) {
            d.threshold.offset_db = detail::parse_double(s, at);
          }));
      v.push_back(detail::custom<D>(
          "static_threshold", "b as the authors' normalised z_s (b = 255 z_s / 2 dB)",
          [](const D& d) { return detail::format_double(d.threshold.offset_db * 2.0 / 255.0); },
          [](D& d, std::string_view s, const std::string& at) {
            d.threshold.offset_db = 255.0 * detail::parse_double(s, at) / 2.0;
          }));
      r.add<D>("bfar", "BFAR: CA-CFAR with an affine threshold S = T*Z + b", {}, p::bfar,
               std::move(v));
    }
    {
      using X = k_strongest;
      std::vector<parameter<X>> v{
          count_parameter<X>("k", "points per azimuth", &X::k),
          real_parameter<X>("z_min", "static floor on z = b/255", &X::z_min)};
      detail::add_range(v);
      r.add<X>("kstrong", "K-strongest bins per azimuth", {}, presets::kstrong, std::move(v));
    }
    {
      using X = cen2018;
      std::vector<parameter<X>> v{
          real_parameter<X>("sigma", "w_binom: Gaussian sigma in bins", &X::sigma_bins,
                            {.min = 0.0,
                             .max = 1000.0,
                             .min_open = true,
                             .max_reason = "a sanity bound: the kernel spans 6 sigma bins"}),
          real_parameter<X>("zq", "threshold factor z_q", &X::zq, detail::positive_metres),
          flag_parameter<X>("multipath", "remove multipath copies (paper option)",
                            &X::remove_multipath),
          real_parameter<X>("multipath_distance", "d_thresh for multipath removal",
                            &X::multipath_distance, detail::metres_range)};
      detail::add_range(v);
      r.add<X>("cen2018", "Cen 2018: unbiased, smoothed, attenuated, z_q sigma_q threshold", {},
               presets::c18, std::move(v));
    }
    {
      using X = cen2019;
      std::vector<parameter<X>> v{
          count_parameter<X>("l_max", "regions to grow", &X::l_max,
                             {.min = 1, .max = 100000000, .max_reason = "regions grown per scan"}),
          count_parameter<X>("width", "as coded: window width of the column shift", &X::width),
          count_parameter<X>("guard", "as coded: guard cells of the column shift", &X::guard)};
      detail::add_range(v);
      r.add<X>("cen2019", "Cen 2019: gradient-weighted region growing", {}, presets::c19,
               std::move(v));
    }
    {
      using X = cfear;
      std::vector<parameter<X>> v{
          count_parameter<X>("k", "K-strongest points per azimuth", &X::k),
          real_parameter<X>("z_min", "static floor on z = b/255", &X::z_min),
          real_parameter<X>("r", "neighbourhood radius (m)", &X::r, detail::positive_metres),
          real_parameter<X>("f", "paper: resampling factor, grid r/f (unused as coded)", &X::f,
                            detail::positive_metres)};
      detail::add_range(v);
      r.add<X>("cfear",
               "CFEAR filtering: K-strongest, grid, neighbourhood means. As coded the grid is "
               "0.5 m whatever f; paper fidelity r/f (presets: f = 1, the paper's fixed 0.5 m)",
               {}, presets::cfear_filter, std::move(v));
    }
    return r;
  }();
  return reg;
}

}  // namespace radar_extract::extractors
