// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// A user's threshold rule S = T*Z + b (b in the detector's power domain), declared linear
// by its bound rule's `linear()`: the detector then gives it every linear fast path (the
// vectorised decide loop, the OS/TM and VI pre-screens) although it is not a shipped type.
#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/fidelity.hpp>
#include <radar_extract/cfar/linear_form.hpp>

namespace example {

struct margin_threshold {
  double scale = 1.0;   ///< T
  double margin = 0.0;  ///< b, added to T*Z in the detector's power domain

  struct bound {
    double scale;
    double margin;
    [[nodiscard]] radar_extract::cfar::cell_state decide(double cut, double z) const noexcept {
      return cut > scale * z + margin ? radar_extract::cfar::cell_state::detected
                                      : radar_extract::cfar::cell_state::clear;
    }
    /// The opt-in: `decide` is exactly S = scale*Z + margin (cfar::LinearRule).
    [[nodiscard]] radar_extract::cfar::linear_form linear() const noexcept {
      return {scale, margin, false};
    }
  };
  template <class Law>
  [[nodiscard]] bound bind(const Law& /*law*/, radar_extract::cfar::fidelity /*mode*/) const {
    return {scale, margin};
  }
};

/// The same rule with no hook: what the detector runs for a rule it knows nothing about (the
/// plain per-cell definition), the reference the linear fast paths are checked against.
struct opaque_margin_threshold {
  margin_threshold inner;
  struct bound {
    margin_threshold::bound inner;
    [[nodiscard]] radar_extract::cfar::cell_state decide(double cut, double z) const noexcept {
      return inner.decide(cut, z);
    }
  };
  template <class Law>
  [[nodiscard]] bound bind(const Law& law, radar_extract::cfar::fidelity mode) const {
    return {inner.bind(law, mode)};
  }
};

}  // namespace example

#include <cstddef>

#include <radar_extract/cfar/concepts.hpp>

namespace example {

/// Estimator E reduced to its generic form `estimate` (with E's window hooks, so the window
/// is the same): the per-cell definition, which every fast path must reproduce.
template <radar_extract::cfar::ClutterEstimator E>
struct per_cell {
  E inner;
  [[nodiscard]] double estimate(const radar_extract::cfar::reference_cells& c) const {
    return static_cast<double>(inner.estimate(c));
  }
  void validate(const radar_extract::cfar::reference_window& w, radar_extract::cfar::fidelity mode)
      const requires radar_extract::cfar::ValidatesWindow<E> {
    inner.validate(w, mode);
  }
  [[nodiscard]] std::size_t guard(const radar_extract::cfar::reference_window& w,
                                  radar_extract::cfar::fidelity mode) const requires
      radar_extract::cfar::ChoosesGuard<E> {
    return inner.guard(w, mode);
  }
};

}  // namespace example
