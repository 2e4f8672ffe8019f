// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <string>
#include <string_view>

#include <radar_extract/cfar/fidelity.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/parameter.hpp>

namespace radar_extract::cfar {

/// Reads "paper" or "as_coded" (also "as-coded"); throws input_error naming `where`.
[[nodiscard]] inline fidelity parse_fidelity(std::string_view text, const std::string& where) {
  if (text == "paper") return fidelity::paper;
  if (text == "as_coded" || text == "as-coded") return fidelity::as_coded;
  throw input_error(where, "'" + std::string(text) + "' is not a fidelity (paper, as_coded)");
}

/// The `fidelity` text parameter of every detector and extractor, bound to `member`.
template <class X>
[[nodiscard]] parameter<X> fidelity_parameter(fidelity X::*member) {
  return accessor_parameter<X>(
      "fidelity", "paper or as_coded", "paper or as_coded",
      [member](const X& x) {
        return std::string(x.*member == fidelity::paper ? "paper" : "as_coded");
      },
      [member](X& x, std::string_view text, const std::string& where) {
        x.*member = parse_fidelity(text, where);
      });
}

}  // namespace radar_extract::cfar
