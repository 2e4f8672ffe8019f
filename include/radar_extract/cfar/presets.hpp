// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <radar_extract/cfar/dataset.hpp>
#include <radar_extract/cfar/variants.hpp>

namespace radar_extract::cfar {

/// @brief The paper's Table I tuned parameters, in as-coded fidelity, with the fixed ones of
/// Section IV-B and the released vtr_testing_radar config: window width 101 (50 cells per
/// side), guard 5 (OS/TM: none, as coded), gate 2-80 m, OS k = 50, IS N_TI = 43 (I = 6),
/// VI K_MR = 1.5. The scan supplies resolution and range offset (Boreas: -0.31 m).
namespace presets {

/// Range resolution of each dataset in metres per bin.
[[nodiscard]] constexpr double resolution(dataset d) noexcept {
  return d == dataset::f1 ? 0.0596 : 0.04381;
}
/// Boreas range offset in metres used by the paper's configs.
inline constexpr double boreas_range_offset_m = -0.31;

/// Fixed window of all presets.
inline constexpr reference_window paper_window{5, 50};
/// Fixed range gate of all presets.
inline constexpr range_gate paper_gate{2.0, 80.0};

[[nodiscard]] constexpr ca_cfar ca(dataset d) noexcept {
  return {.estimator = {},
          .threshold = {d == dataset::f1 ? 35.0 : 55.0},
          .window = paper_window,
          .gate = paper_gate};
}
[[nodiscard]] constexpr cago_cfar cago(dataset d) noexcept {
  return {.estimator = {},
          .threshold = {d == dataset::f1 ? 25.0 : 50.0},
          .window = paper_window,
          .gate = paper_gate};
}
[[nodiscard]] constexpr caso_cfar caso(dataset d) noexcept {
  return {.estimator = {},
          .threshold = {d == dataset::f1 ? 400.0 : 3700.0},
          .window = paper_window,
          .gate = paper_gate};
}
/// IS: T = beta_I (15 / 5), alpha (0.075 / 0.003), N_TI = 43 (I = 6). In the paper fidelity
/// with the code's half-window sums (literal = false), the scale Table I's beta_I was tuned on;
/// literal = true reads the text's means word for word (~5x the points at F2).
[[nodiscard]] constexpr is_cfar is(dataset d) noexcept {
  return {.estimator = {.alpha = d == dataset::f1 ? 0.075 : 0.003,
                        .n_ti = 43,
                        .interferers = 6,
                        .literal = false},
          .threshold = {d == dataset::f1 ? 15.0 : 5.0},
          .window = paper_window,
          .gate = paper_gate};
}
/// VI: T = C_N (400 / 2000), V = K_VI = 5, R = K_MR = 1.5.
[[nodiscard]] constexpr vi_cfar vi(dataset d) noexcept {
  return {.estimator = {.k_vi = 5.0, .k_mr = 1.5},
          .threshold = {d == dataset::f1 ? 400.0 : 2000.0},
          .window = paper_window,
          .gate = paper_gate};
}
/// OS: T (120 / 1000), k = 50 (0-based as coded: the 51st smallest of 100), no guard.
[[nodiscard]] constexpr os_cfar os(dataset d) noexcept {
  return {.estimator = {.k = 50},
          .threshold = {d == dataset::f1 ? 120.0 : 1000.0},
          .window = paper_window,
          .gate = paper_gate};
}
/// TM: T (100 / 1050), N_T = N1 = N2 (30 / 44), no guard.
[[nodiscard]] constexpr tm_cfar tm(dataset d) noexcept {
  const std::size_t nt = d == dataset::f1 ? 30 : 44;
  return {.estimator = {.n1 = nt, .n2 = nt},
          .threshold = {d == dataset::f1 ? 100.0 : 1050.0},
          .window = paper_window,
          .gate = paper_gate};
}
/// MSCA: T (100 / 400), M (8 / 10).
[[nodiscard]] constexpr msca_cfar msca(dataset d) noexcept {
  return {.estimator = {.m = d == dataset::f1 ? std::size_t{8} : std::size_t{10}},
          .threshold = {d == dataset::f1 ? 100.0 : 400.0},
          .window = paper_window,
          .gate = paper_gate};
}
/// BFAR: T (15 / 12.5), b = 19.125 / 38.25 dB, i.e. the code's static threshold z_s =
/// 0.15 / 0.3 (b = 255 z_s / 2; Table I prints 19.13 rounded).
[[nodiscard]] constexpr cfar::bfar bfar(dataset d) noexcept {
  return {.estimator = {},
          .threshold = affine_threshold::from_normalised(d == dataset::f1 ? 15.0 : 12.5,
                                                         d == dataset::f1 ? 0.15 : 0.3),
          .window = paper_window,
          .gate = paper_gate};
}

}  // namespace presets
}  // namespace radar_extract::cfar
