// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <string>
#include <string_view>

#include <radar_extract/parameter.hpp>

namespace radar_extract::extractors::detail {

/// "where" for a parameter in messages: `extractor.parameter`.
[[nodiscard]] inline std::string where(std::string_view extractor, std::string_view key) {
  return std::string(extractor) + "." + std::string(key);
}

/// Shortest decimal text that reads back as `v` (parameter values as text).
[[nodiscard]] inline std::string format_double(double v) {
  return radar_extract::detail::value_text(v);
}

}  // namespace radar_extract::extractors::detail
