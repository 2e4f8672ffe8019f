// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <radar_extract/cfar/fidelity_parameter.hpp>
#include <radar_extract/parameter.hpp>
#include <radar_extract/parse_value.hpp>

namespace radar_extract::extractors::detail {

/// The parameters every non-CFAR extractor shares, bound to its `min_range_m`, `max_range_m`
/// and `mode` fields: `min_range`, `max_range` (m) and `fidelity`.
template <class X>
[[nodiscard]] parameter_table<X> range_parameters() {
  return {
      real_parameter<X>("min_range", "closest range tested (m)", &X::min_range_m, metres_range),
      real_parameter<X>("max_range", "farthest range tested (m)", &X::max_range_m, metres_range),
      cfar::fidelity_parameter(&X::mode)};
}

}  // namespace radar_extract::extractors::detail
