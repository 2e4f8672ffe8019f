// SPDX-License-Identifier: BSD-3-Clause
#pragma once

namespace radar_extract::cfar {

/// @brief The linear form of a bound threshold rule, `S = scale*Z + offset`: the rule's
/// `decide(cut, z)` is exactly
/// `skip_below_offset && cut < offset ? skipped : cut > scale*z + offset ? detected : clear`
/// (in double arithmetic, in that order). A bound rule returning it from `linear()` is a
/// `LinearRule` (cfar/concepts.hpp) and gets the detector's linear fast paths.
struct linear_form {
  double scale = 1.0;              ///< T
  double offset = 0.0;             ///< b, in the detector's power domain
  bool skip_below_offset = false;  ///< a CUT below b is `skipped` (BFAR as coded)
};

}  // namespace radar_extract::cfar
