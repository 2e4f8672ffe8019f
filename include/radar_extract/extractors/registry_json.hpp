// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Kept apart from registry.hpp so that the core target does not need nlohmann-json.
#include <string>

#include <nlohmann/json.hpp>

#include <radar_extract/error.hpp>
#include <radar_extract/extractors/registry.hpp>

namespace radar_extract::extractors {

/// Parameters from a JSON object `{"k": 20, "r": 0.5, "fidelity": "paper"}`; numbers, booleans
/// and strings are accepted. Throws input_error naming the bad key.
[[nodiscard]] inline parameter_map parameters_from_json(const nlohmann::json& j,
                                                        const std::string& where = "parameters") {
  if (!j.is_object()) throw input_error(where, "must be a JSON object of name: value");
  parameter_map out;
  for (const auto& [key, value] : j.items()) {
    if (value.is_string())
      out.emplace_back(key, value.get<std::string>());
    else if (value.is_boolean())
      out.emplace_back(key, value.get<bool>() ? "true" : "false");
    else if (value.is_number_integer() || value.is_number_unsigned())
      out.emplace_back(key, value.dump());
    else if (value.is_number_float())
      out.emplace_back(key, detail::format_double(value.get<double>()));
    else
      throw input_error(where + "." + key, "must be a number, a boolean or a string");
  }
  return out;
}

/// Creates an extractor from `{"extractor": "cfear", "preset": "paper-F1", "parameters":
/// {...}}` ("preset" and "parameters" optional) through `reg`. Unknown keys are errors.
[[nodiscard]] inline any_extractor make_extractor(const nlohmann::json& config,
                                                  const registry& reg = registry::builtin()) {
  if (!config.is_object()) throw input_error("extractor config", "must be a JSON object");
  for (const auto& [key, value] : config.items()) {
    (void)value;
    if (key != "extractor" && key != "preset" && key != "parameters")
      throw input_error("extractor config." + key,
                        "unknown key; valid keys: extractor, preset, parameters");
  }
  if (!config.contains("extractor") || !config["extractor"].is_string())
    throw input_error("extractor config.extractor", "missing or not a string");
  std::string preset;
  if (config.contains("preset")) {
    if (!config["preset"].is_string())
      throw input_error("extractor config.preset", "must be a string");
    preset = config["preset"].get<std::string>();
  }
  parameter_map params;
  if (config.contains("parameters"))
    params = parameters_from_json(config["parameters"], "extractor config.parameters");
  return reg.make(config["extractor"].get<std::string>(), preset, params);
}

}  // namespace radar_extract::extractors
