// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>

#include <radar_extract/parameter.hpp>

namespace radar_extract::cfar {

/// @brief Guard and reference cells per side of the cell under test (CUT) j.
/// Lagging half: bins [j-guard-cells, j-guard-1]; leading half: [j+guard+1, j+guard+cells].
/// The paper's "width 101" is `cells = 50` (N = 100 reference cells), guard 5.
struct reference_window {
  std::size_t guard = 5;   ///< guard cells on each side
  std::size_t cells = 50;  ///< reference cells on each side (w2 in the authors' code)

  /// Text parameters: `guard`, `cells`, and `width`, the authors' total window width.
  [[nodiscard]] static parameter_table<reference_window> parameters() {
    using W = reference_window;
    return {count_parameter<W>("guard", "guard cells per side", &W::guard),
            count_parameter<W>("cells", "reference cells per side (w2)", &W::cells),
            accessor_parameter<W>(
                "width", "the authors' window width (cells = width/2; even widths grow by one)",
                describe(any_count), [](const W& w) { return std::to_string(2 * w.cells + 1); },
                [](W& w, std::string_view text, const std::string& where) {
                  w.cells = static_cast<std::size_t>(parse_count(text, where)) / 2;
                })};
  }

  /// Total reference cells N.
  [[nodiscard]] constexpr std::size_t size() const noexcept { return 2 * cells; }
  /// Bins the window reaches on either side of the CUT.
  [[nodiscard]] constexpr std::size_t reach() const noexcept { return guard + cells; }
};

}  // namespace radar_extract::cfar
