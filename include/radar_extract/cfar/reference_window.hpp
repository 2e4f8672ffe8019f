// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>

namespace radar_extract::cfar {

/// @brief Guard and reference cells per side of the cell under test (CUT) j.
/// Lagging half: bins [j-guard-cells, j-guard-1]; leading half: [j+guard+1, j+guard+cells].
/// The paper's "width 101" is `cells = 50` (N = 100 reference cells), guard 5.
struct reference_window {
  std::size_t guard = 5;   ///< guard cells on each side
  std::size_t cells = 50;  ///< reference cells on each side (w2 in the authors' code)

  /// Total reference cells N.
  [[nodiscard]] constexpr std::size_t size() const noexcept { return 2 * cells; }
  /// Bins the window reaches on either side of the CUT.
  [[nodiscard]] constexpr std::size_t reach() const noexcept { return guard + cells; }
};

}  // namespace radar_extract::cfar
