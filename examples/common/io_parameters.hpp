// SPDX-License-Identifier: BSD-3-Clause
// The `--param io.KEY=VALUE` keys of the programs that read recorded datasets (odometry,
// compare_extractors): one description, one grammar, one message for an unknown key.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <radar_extract/error.hpp>
#include <radar_extract/io/dataset_spec.hpp>
#include <radar_extract/parameter.hpp>

#include "program.hpp"

namespace program {

/// A range override of recorded scans, within `range` (unset unless given).
inline radar_extract::parameter<radar_extract::io::recorded_options> io_override(
    std::string name, std::string help,
    std::optional<double> radar_extract::io::recorded_options::*member,
    radar_extract::real_range range) {
  using radar_extract::io::recorded_options;
  return {std::move(name),
          std::move(help),
          radar_extract::describe(range),
          [member, range](recorded_options& o, std::string_view v, const std::string& at) {
            o.*member = radar_extract::parse_real(v, at, range);
          },
          [member](const recorded_options& o) {
            return o.*member ? radar_extract::detail::value_text(*(o.*member))
                             : std::string("unset");
          },
          [member, range](const recorded_options& o, const std::string& at) {
            if (o.*member) (void)radar_extract::check_real(*(o.*member), at, range);
          }};
}

/// The io.* keys: the range of a bin of recorded scans, any layout.
inline const radar_extract::parameter_table<radar_extract::io::recorded_options>& io_parameters() {
  using radar_extract::io::recorded_options;
  static const radar_extract::parameter_table<recorded_options> table{
      io_override("range_offset", "range of bin 0 (m)", &recorded_options::range_offset,
                  range_offset),
      io_override("range_resolution", "m per bin", &recorded_options::range_resolution,
                  range_resolution)};
  return table;
}

/// Sets io.`key` (the part after `io.`) from `value`; messages name `--param io.KEY`.
inline void apply_io_parameter(radar_extract::io::recorded_options& o, const std::string& key,
                               std::string_view value) {
  const auto* p = radar_extract::find_parameter(io_parameters(), key);
  if (p == nullptr) {
    std::string names;
    for (const auto& q : io_parameters()) names += (names.empty() ? "" : ", ") + q.name;
    throw radar_extract::input_error("--param io." + key, "valid io keys: " + names);
  }
  p->set(o, value, "--param io." + key);
}

}  // namespace program
