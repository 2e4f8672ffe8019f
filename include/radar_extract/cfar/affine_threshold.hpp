// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/fidelity.hpp>
#include <radar_extract/cfar/linear_form.hpp>
#include <radar_extract/parameter.hpp>

namespace radar_extract::cfar {

/// @brief BFAR's rule `S = T*Z + b`. `offset_db` is b in dB (Table I's unit; the Navtech
/// byte is half-dB, so b dB is byte 2b) and is converted by the detector law: for the
/// square law b becomes `10^(2b/10)`, the "squared watts" of the paper's footnote, which is
/// the authors' `(10^(255*z_s/20))^2` for `b = 255*z_s/2`.
/// As coded, a cell whose power is below the converted b is `skipped` (the code's
/// `continue` before the run-closing branch, so weak gaps do not end a run).
struct affine_threshold {
  double scale = 1.0;      ///< T
  double offset_db = 0.0;  ///< b in dB

  /// Text parameters: `threshold` (T), `offset_db` (b) and `static_threshold` (b as z_s).
  [[nodiscard]] static parameter_table<affine_threshold> parameters() {
    using A = affine_threshold;
    return {
        real_parameter<A>("threshold", "scale factor T", &A::scale, positive),
        real_parameter<A>("offset_db", "static offset b in dB (S = T*Z + b)", &A::offset_db),
        accessor_parameter<A>(
            "static_threshold", "b as the authors' normalised z_s (b = 255 z_s / 2 dB)",
            describe(any_finite),
            [](const A& a) { return radar_extract::detail::value_text(a.offset_db * 2.0 / 255.0); },
            [](A& a, std::string_view text, const std::string& where) {
              a.offset_db = 255.0 * parse_real(text, where) / 2.0;
            })};
  }

  /// b from the authors' normalised static threshold z_s (b = 255*z_s/2 dB).
  [[nodiscard]] static constexpr affine_threshold from_normalised(double t, double z_s) noexcept {
    return {t, 255.0 * z_s / 2.0};
  }

  /// The rule with b converted to the detector's power domain.
  struct bound {
    double scale;
    double offset;  ///< b in the detector's domain
    bool skip_below_offset;
    [[nodiscard]] cell_state decide(double cut, double z) const noexcept {
      if (skip_below_offset && cut < offset) return cell_state::skipped;
      return cut > scale * z + offset ? cell_state::detected : cell_state::clear;
    }
    /// The threshold S for clutter z (lets the detector spot near-ties).
    [[nodiscard]] double level(double z) const noexcept { return scale * z + offset; }
    /// S = T*Z + b, skipping below b as coded: a LinearRule (the linear fast paths).
    [[nodiscard]] linear_form linear() const noexcept { return {scale, offset, skip_below_offset}; }
  };
  template <class Law>
  [[nodiscard]] bound bind(const Law& law, fidelity mode) const {
    return {scale, law.power(2.0 * offset_db), mode == fidelity::as_coded};
  }
};

}  // namespace radar_extract::cfar
