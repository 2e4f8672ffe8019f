// SPDX-License-Identifier: BSD-3-Clause
#pragma once

namespace radar_extract::cfar {

/// @brief Which definition a detector follows.
/// `paper`: Section III of "The Finer Points" (textbook CFAR). `as_coded`: the authors'
/// published vtr3 code, quirks included (see docs/cfar.md); the Table I presets use it.
enum class fidelity { paper, as_coded };

}  // namespace radar_extract::cfar
