// SPDX-License-Identifier: BSD-3-Clause
// compare_extractors: the fingerprint of the code this program was built from (the library's
// headers, the program's sources, compiler, flags, Eigen and Ceres versions), generated at
// build time into one small unit (cmake/radar_extract_code_fingerprint.cmake). Stored units
// are keyed on it, so results computed by other code are recomputed, not reused.
#pragma once

namespace study {

/// 16 hex digits; changes whenever an input's content or the build changes.
[[nodiscard]] const char* code_fingerprint() noexcept;

}  // namespace study
