// SPDX-License-Identifier: BSD-3-Clause
#pragma once

/// @file The nine CFAR variants of "The Finer Points", as aliases of one detector.
#include <radar_extract/cfar/affine_threshold.hpp>
#include <radar_extract/cfar/cell_average.hpp>
#include <radar_extract/cfar/detector.hpp>
#include <radar_extract/cfar/greatest_of.hpp>
#include <radar_extract/cfar/interference_switching.hpp>
#include <radar_extract/cfar/minimum_selected.hpp>
#include <radar_extract/cfar/order_statistic.hpp>
#include <radar_extract/cfar/scaled_threshold.hpp>
#include <radar_extract/cfar/smallest_of.hpp>
#include <radar_extract/cfar/trimmed_mean.hpp>
#include <radar_extract/cfar/variability_index.hpp>

namespace radar_extract::cfar {

using ca_cfar = detector<cell_average>;                 ///< CA-CFAR
using cago_cfar = detector<greatest_of>;                ///< CAGO-CFAR
using caso_cfar = detector<smallest_of>;                ///< CASO-CFAR
using is_cfar = detector<interference_switching>;       ///< IS-CFAR (T is beta_I)
using vi_cfar = detector<variability_index>;            ///< VI-CFAR (T is C_N)
using os_cfar = detector<order_statistic>;              ///< OS-CFAR
using tm_cfar = detector<trimmed_mean>;                 ///< TM-CFAR
using msca_cfar = detector<minimum_selected>;           ///< MSCA-CFAR
using bfar = detector<cell_average, affine_threshold>;  ///< BFAR: S = T*Z + b

}  // namespace radar_extract::cfar
