// SPDX-License-Identifier: BSD-3-Clause
#pragma once

namespace radar_extract::cfar {

/// The two Boreas datasets of the paper: F1 = old firmware (0.0596 m/bin), F2 = new
/// firmware (0.04381 m/bin).
enum class dataset { f1, f2 };

}  // namespace radar_extract::cfar
