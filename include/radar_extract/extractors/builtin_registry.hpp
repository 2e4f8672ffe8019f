// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The definition of registry::builtin(): the paper's 13 extractors with their presets.
// Included by registry.hpp (header-only use) or compiled once on its own when
// RADAR_EXTRACT_SEPARATE_BUILTIN_REGISTRY is defined (see registry.hpp).

#include <radar_extract/cfar/presets.hpp>
#include <radar_extract/cfar/variants.hpp>
#include <radar_extract/extractors/presets.hpp>
#include <radar_extract/extractors/registry.hpp>

namespace radar_extract::extractors {

RADAR_EXTRACT_BUILTIN_REGISTRY_INLINE const registry& registry::builtin() {
  static const registry reg = [] {
    namespace p = cfar::presets;
    registry r;
    r.add<cfar::ca_cfar>("ca", "CA-CFAR: Z = mean of both halves", {}, p::ca);
    r.add<cfar::cago_cfar>("cago", "CAGO-CFAR: Z = larger half mean", {}, p::cago);
    r.add<cfar::caso_cfar>("caso", "CASO-CFAR: Z = smaller half mean", {}, p::caso);
    r.add<cfar::is_cfar>(
        "is",
        "IS-CFAR (interference switching); threshold is beta_I. Paper fidelity with the paper "
        "presets: the text's switch on I with the code's sums (literal=false), which reproduces "
        "Table I's point counts; literal=true reads the text's means word for word (~5x the "
        "points at F2)",
        {}, p::is);
    r.add<cfar::vi_cfar>("vi", "VI-CFAR (variability index); threshold is C_N", {}, p::vi);
    r.add<cfar::os_cfar>("os",
                         "OS-CFAR: Z = k-th smallest reference cell (as coded, cells at the "
                         "threshold decided with the authors' float powers)",
                         {}, p::os);
    r.add<cfar::tm_cfar>("tm", "TM-CFAR: Z = trimmed mean of the sorted window", {}, p::tm);
    r.add<cfar::msca_cfar>("msca", "MSCA-CFAR: minimum-selected cell averaging", {}, p::msca);
    r.add<cfar::bfar>("bfar", "BFAR: CA-CFAR with an affine threshold S = T*Z + b", {}, p::bfar);
    r.add<k_strongest>("kstrong", "K-strongest bins per azimuth", {}, presets::kstrong);
    r.add<cen2018>("cen2018", "Cen 2018: unbiased, smoothed, attenuated, z_q sigma_q threshold", {},
                   presets::c18);
    r.add<cen2019>("cen2019", "Cen 2019: gradient-weighted region growing", {}, presets::c19);
    r.add<cfear>("cfear",
                 "CFEAR filtering: K-strongest, grid, neighbourhood means. As coded the grid is "
                 "0.5 m whatever f; paper fidelity r/f (presets: f = 1, the paper's fixed 0.5 m)",
                 {}, presets::cfear_filter);
    return r;
  }();
  return reg;
}

}  // namespace radar_extract::extractors
