// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/fidelity.hpp>
#include <radar_extract/cfar/linear_form.hpp>
#include <radar_extract/parameter.hpp>

namespace radar_extract::cfar {

/// @brief `S = T*Z`; a cell is detected when its power is strictly greater than S.
/// For T from a target Pfa see cfar/analysis.hpp (e.g. `analysis::ca_scale(pfa, n)`).
struct scaled_threshold {
  double scale = 1.0;  ///< T

  /// Text parameter: `threshold` (T).
  [[nodiscard]] static parameter_table<scaled_threshold> parameters() {
    return {real_parameter<scaled_threshold>("threshold", "scale factor T (IS: beta_I, VI: C_N)",
                                             &scaled_threshold::scale, positive)};
  }

  /// The rule bound to a detector law and fidelity (nothing to precompute here).
  struct bound {
    double scale;
    [[nodiscard]] cell_state decide(double cut, double z) const noexcept {
      return cut > scale * z ? cell_state::detected : cell_state::clear;
    }
    /// The threshold S for clutter z (lets the detector spot near-ties).
    [[nodiscard]] double level(double z) const noexcept { return scale * z; }
    /// S = T*Z + 0: a LinearRule (the detector's linear fast paths).
    [[nodiscard]] linear_form linear() const noexcept { return {scale, 0.0, false}; }
  };
  template <class Law>
  [[nodiscard]] bound bind(const Law& /*law*/, fidelity /*mode*/) const noexcept {
    return {scale};
  }
};

}  // namespace radar_extract::cfar
