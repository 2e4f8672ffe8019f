// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <radar_extract/odometry/ct_icp/settings.hpp>
#include <radar_extract/parameter.hpp>

namespace radar_extract::odometry {

/// The `key` names `apply_parameter` accepts (ct_icp_settings::parameters), for help texts.
[[nodiscard]] inline std::vector<std::string> settings_parameter_names() {
  return parameter_names(ct_icp_settings::parameters());
}

/// @brief Sets one `ct_icp_settings` field from text with the grammar and range its group
/// declares (ct_icp/*_settings.hpp; booleans true|false|1|0|on|off|yes|no). Throws
/// input_error naming `where`: a program passes the option as its user typed it (e.g.
/// "--param icp.KEY").
inline void apply_parameter(ct_icp_settings& s, std::string_view key, std::string_view value,
                            const std::string& where) {
  set_parameter(ct_icp_settings::parameters(), s, key, value, where);
}

/// The same, for library callers (Python): the error names "odometry parameter 'KEY'".
inline void apply_parameter(ct_icp_settings& s, std::string_view key, std::string_view value) {
  apply_parameter(s, key, value, "odometry parameter '" + std::string(key) + "'");
}

/// One line per key: name, help, allowed values and default (`prefix` before each name).
[[nodiscard]] inline std::string settings_help(std::string_view prefix = "") {
  return parameter_help(ct_icp_settings::parameters(), ct_icp_settings{}, prefix);
}

}  // namespace radar_extract::odometry
