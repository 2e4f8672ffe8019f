// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <radar_extract/cfar/fidelity.hpp>

namespace radar_extract::extractors {

/// @brief Which definition an extractor follows: `paper` (Section III of "The Finer Points")
/// or `as_coded` (the authors' published vtr3 code, quirks included; the Table I presets run
/// in this mode). The same enumeration as the CFAR layer's, so one option drives all 13.
using fidelity = cfar::fidelity;

}  // namespace radar_extract::extractors
