// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>

namespace radar_extract::cfar {

/// @brief Outcome of testing one cell. `skipped` neither extends nor closes a run (BFAR's
/// as-coded `continue` for cells below the static floor).
enum class cell_state : std::uint8_t { clear = 0, detected = 1, skipped = 2 };

}  // namespace radar_extract::cfar
