// SPDX-License-Identifier: BSD-3-Clause
// compare_extractors: the odometry settings every unit runs with (`--param icp.KEY=VALUE`, the
// keys the `odometry` program takes) and their text in the unit keys and the report.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/odometry/ct_icp/settings.hpp>
#include <radar_extract/parameter.hpp>

namespace study {

using odometry_settings = radar_extract::odometry::ct_icp_settings;

/// @brief Sets odometry setting `key` (without "icp.") from `value`; throws input_error
/// naming `--param icp.KEY` and the value. The value kept is the one its text shows (10
/// significant digits), so the unit key, which holds that text, names exactly what runs.
inline void apply_odometry_parameter(odometry_settings& s, std::string_view key,
                                     std::string_view value) {
  const std::string where = "--param icp." + std::string(key);
  const auto& table = odometry_settings::parameters();
  radar_extract::set_parameter(table, s, key, value, where);  // an unknown key lists the valid
  for (const auto& p : table)
    if (p.name == key) p.set(s, p.get(s), where);
}

/// Checks the settings as a whole (the bounds joining two keys), naming `--param icp.*`.
inline void validate_odometry_settings(const odometry_settings& s) {
  try {
    s.validate();
  } catch (const radar_extract::input_error& e) {
    throw radar_extract::input_error("--param icp.*", e.what());
  }
}

/// The settings that differ from ct_icp's defaults: (key, value text) in the settings' order.
[[nodiscard]] inline std::vector<std::pair<std::string, std::string>> changed_odometry_settings(
    const odometry_settings& s) {
  const odometry_settings defaults;
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& p : odometry_settings::parameters())
    if (std::string v = p.get(s); v != p.get(defaults)) out.emplace_back(p.name, std::move(v));
  return out;
}

/// @brief The odometry's part of a unit's dataset version: "ct_icp-defaults" (what every unit
/// stored before `--param icp.*` existed says, so those stay valid) or "ct_icp:KEY=VALUE,..."
/// with the changed settings in the settings' order (not the command line's).
[[nodiscard]] inline std::string odometry_version(const odometry_settings& s) {
  const auto changed = changed_odometry_settings(s);
  if (changed.empty()) return "ct_icp-defaults";
  std::string v = "ct_icp:";
  for (std::size_t i = 0; i < changed.size(); ++i)
    v += (i ? "," : "") + changed[i].first + "=" + changed[i].second;
  return v;
}

/// For the report: "icp.KEY=VALUE ..." of the changed settings, empty when all are defaults.
[[nodiscard]] inline std::string changed_odometry_text(const odometry_settings& s) {
  std::string t;
  for (const auto& [k, v] : changed_odometry_settings(s))
    t += (t.empty() ? "icp." : " icp.") + k + "=" + v;
  return t;
}

}  // namespace study
