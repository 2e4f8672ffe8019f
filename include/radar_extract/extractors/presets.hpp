// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <radar_extract/cfar/presets.hpp>
#include <radar_extract/extractors/cen2018.hpp>
#include <radar_extract/extractors/cen2019.hpp>
#include <radar_extract/extractors/cfear.hpp>
#include <radar_extract/extractors/k_strongest.hpp>

/// @brief The paper's Table I parameters for K-strongest, C18, C19 and CFEAR on the F1 (old
/// Boreas firmware, 0.0596 m/bin) and F2 (new firmware, 0.04381 m/bin) datasets, as coded,
/// gate 2-80 m, next to the CFAR ones in `cfar::presets`. Parameters Table I does not list come
/// from the released vtr_testing_radar configs: z_min 0.35 (F2; "try 0.25 for older firmware"
/// gives F1's 0.25), Cen 2019 width 101 / guard 5. CFEAR f = 1, so the paper fidelity's grid is
/// the paper's fixed r/f = 0.5 m (Section IV-B); as coded the grid is 0.5 m whatever f (the
/// released config's f = 24 would make a 0.02 m grid in the paper fidelity).
namespace radar_extract::extractors::presets {

using cfar::dataset;

/// K-strongest: k = 5 (F1) / 3 (F2).
[[nodiscard]] constexpr k_strongest kstrong(dataset d) noexcept {
  return {d == dataset::f1 ? std::size_t{5} : std::size_t{3}, d == dataset::f1 ? 0.25 : 0.35, 2.0,
          80.0, fidelity::as_coded};
}
/// Cen 2018: w_binom = 10, zq = 2.75 (F1) / 6, 2 (F2); no multipath removal.
[[nodiscard]] constexpr cen2018 c18(dataset d) noexcept {
  return {d == dataset::f1 ? 10.0 : 6.0, d == dataset::f1 ? 2.75 : 2.0, 2.0, 80.0,
          fidelity::as_coded};
}
/// Cen 2019: l_max = 400 (F1) / 300 (F2).
[[nodiscard]] constexpr cen2019 c19(dataset d) noexcept {
  return {d == dataset::f1 ? std::size_t{400} : std::size_t{300},
          101,
          5,
          2.0,
          80.0,
          fidelity::as_coded};
}
/// CFEAR: k = 20, r = 0.5 m on both (z_min 0.25 / 0.35), f = 1 (grid r/f = 0.5 m).
[[nodiscard]] constexpr cfear cfear_filter(dataset d) noexcept {
  return {20, d == dataset::f1 ? 0.25 : 0.35, 0.5, 1.0, 2.0, 80.0, fidelity::as_coded};
}

}  // namespace radar_extract::extractors::presets
