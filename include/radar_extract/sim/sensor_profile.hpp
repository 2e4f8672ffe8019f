// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <radar_extract/error.hpp>

namespace radar_extract::sim {

/// One knot of the noise-floor shape: mean noise power, on the byte scale (20*log10 of the
/// linear power in sensor counts), at a range in metres. Linear in between, flat outside.
struct noise_knot {
  double range_m = 0.0;
  double level_byte = 0.0;
};

/// Piecewise-linear level (byte scale) of `knots` at `range_m`, flat outside; 0 when empty.
[[nodiscard]] inline double level_at(const std::vector<noise_knot>& knots,
                                     double range_m) noexcept {
  if (knots.empty()) return 0.0;
  if (range_m <= knots.front().range_m) return knots.front().level_byte;
  for (std::size_t k = 1; k < knots.size(); ++k) {
    if (range_m <= knots[k].range_m) {
      const auto& a = knots[k - 1];
      const auto& b = knots[k];
      const double u = (range_m - a.range_m) / (b.range_m - a.range_m);
      return a.level_byte + u * (b.level_byte - a.level_byte);
    }
  }
  return knots.back().level_byte;
}

/// A return fixed to the sensor (vehicle body, roof rack, mounting): seen on every scan in
/// the azimuth sector [from_deg, to_deg) (sensor frame, counter-clockwise from forward) at
/// `range_m`, with mean level `level_byte` (speckled per scan, fixed strength per azimuth).
struct vehicle_return {
  double from_deg = 0.0;
  double to_deg = 0.0;
  double range_m = 0.0;
  double level_byte = 0.0;
};

/// @brief Everything the spinning-radar model needs. Start from a preset (`profile_f1()`,
/// `profile_f2()`, `profile_oxford()`) and override any field.
/// Power scale: the sensor works in linear "counts"; the output byte is
/// round(20*log10(counts)) (half-dB steps), computed after counts are rounded to integers,
/// which reproduces the discrete low values (0, 6, 10, 12, 14, ...) of real Navtech scans.
struct sensor_profile {
  std::string name = "F2";
  // Geometry and timing.
  std::size_t azimuth_count = 400;
  std::size_t bin_count = 3360;
  double range_resolution_m = 0.04381;
  double range_offset_m = -0.31;
  double rotation_hz = 4.0;
  std::uint32_t encoder_size = 5600;
  double encoder_wobble_counts = 0.0;  ///< amplitude of uneven azimuth spacing (old Boreas)
  std::uint8_t flag_value = 255;       ///< per-azimuth flag byte (Oxford "valid")
  // Antenna and range response.
  double beam_width_deg = 1.8;      ///< two-way -3 dB width of the azimuth beam
  double beam_sidelobe_db = -28.0;  ///< floor of the azimuth pattern inside the window
  double beam_window_deg = 2.5;     ///< half window of the explicit main-lobe model
  double azimuth_smear_db = -28.0;  ///< far sidelobes: share spread to neighbouring azimuths
  double azimuth_smear_deg = 2.5;   ///< decay angle of that spread (exponential)
  double range_lobe_m = 0.3;        ///< -3 dB width of the range response (bins oversample it)
  double range_skirt_db = -15.0;    ///< level of the range response skirt (sidelobes)
  double range_skirt_m = 0.15;      ///< decay length of the skirt
  double range_tail_db = -23.0;     ///< blooming behind returns (share, dB)
  double range_tail_m = 2.5;        ///< decay length of the blooming tail
  // Received power.
  double reference_byte = 100.0;     ///< byte of a 0 dB reflector at normal incidence, 10 m
  double range_exponent = 1.4;       ///< received power ~ range^-exponent (after sensor gain)
  double rolloff_start_m = 50.0;     ///< beyond this, an extra loss of...
  double rolloff_db_per_10m = 1.0;   ///< ... this many dB (power) per 10 m
  double incidence_diffuse = 0.35;   ///< diffuse share: cos(incidence)
  double incidence_specular = 0.65;  ///< specular share: cos(incidence)^16
  double scatterer_spread_db = 6.0;  ///< std of each scatterer's fixed strength
  double wall_scatterer_spacing_m = 0.15;
  bool speckle = true;  ///< fluctuate every return (exponential power)
  // Noise and artefacts.
  std::vector<noise_knot> noise_floor = {{0.0, 44.0}, {1.5, 30.0},  {2.5, 8.0},
                                         {6.0, 8.0},  {15.0, 9.0},  {30.0, 9.0},
                                         {60.0, 8.0}, {120.0, 7.2}, {200.0, 7.2}};
  double ghost_threshold_byte = 80.0;       ///< returns stronger than this cast a multipath ghost
  double ghost_attenuation_db = 20.0;       ///< ghost power below its source (dB)
  double interference_probability = 0.001;  ///< per azimuth: a saturated interference line
  double interference_min_byte = 40.0;
  double interference_max_byte = 90.0;
  double doppler_beta_s = 0.0;  ///< range shift = beta * radial speed (0 = off)
  // Diffuse ground clutter (road texture, grass, verges, snow): mean power on the byte scale
  // against range (empty = none), added to the thermal noise and modulated by a log-normal
  // field fixed in the world (value noise on a lattice of `clutter_cell_m`), so it has the
  // patchy spread per azimuth and range of real scans and stays put from scan to scan.
  std::vector<noise_knot> clutter_floor;
  double clutter_spread_db = 0.0;  ///< amplitude of the field at its lattice nodes (dB)
  double clutter_cell_m = 4.0;
  double noise_azimuth_spread_db = 0.0;  ///< per-azimuth receiver gain jitter (std, dB)
  /// -3 dB width of the range response that the noise and clutter speckle passes through, so
  /// that neighbouring bins share it as on real scans (0 = independent speckle per bin).
  double noise_correlation_m = 0.0;
  std::vector<vehicle_return> vehicle_returns;
  double saturation_byte = 0.0;  ///< receiver compression: bytes approach this (0 = none)
  double max_range_m = 0.0;      ///< ignore the scene beyond this (0 = the last bin)

  [[nodiscard]] double period_s() const noexcept { return 1.0 / rotation_hz; }
  [[nodiscard]] double last_range_m() const noexcept {
    return static_cast<double>(bin_count) * range_resolution_m + range_offset_m;
  }
  [[nodiscard]] double effective_max_range_m() const noexcept {
    return max_range_m > 0.0 ? std::min(max_range_m, last_range_m()) : last_range_m();
  }
  /// Mean noise power (byte scale) at a range.
  [[nodiscard]] double noise_level_byte(double range_m) const noexcept {
    return level_at(noise_floor, range_m);
  }
};

/// Throws input_error naming the first field the model cannot use.
inline void validate(const sensor_profile& p) {
  const auto bad = [&](const char* field, const char* why) {
    throw input_error("sensor_profile(" + p.name + ")." + field, why);
  };
  if (p.azimuth_count < 8 || p.azimuth_count > 100000)
    bad("azimuth_count", "must be in [8, 100000]");
  if (p.bin_count < 16 || p.bin_count > 100000) bad("bin_count", "must be in [16, 100000]");
  if (!(p.range_resolution_m > 0.0) || !std::isfinite(p.range_resolution_m))
    bad("range_resolution_m", "must be positive");
  if (!std::isfinite(p.range_offset_m)) bad("range_offset_m", "must be finite");
  if (!(p.rotation_hz > 0.0) || !(p.rotation_hz <= 100.0))
    bad("rotation_hz", "must be in (0, 100]");
  if (p.encoder_size < p.azimuth_count || p.encoder_size > 65536)
    bad("encoder_size", "must be >= azimuth_count and <= 65536");
  if (!(p.encoder_wobble_counts >= 0.0)) bad("encoder_wobble_counts", "must be >= 0");
  if (!(p.beam_width_deg > 0.05) || !(p.beam_width_deg < 30.0))
    bad("beam_width_deg", "must be in (0.05, 30)");
  if (!(p.beam_window_deg >= p.beam_width_deg / 2) || !(p.beam_window_deg < 45.0))
    bad("beam_window_deg", "must be in [beam_width_deg/2, 45)");
  if (!(p.azimuth_smear_deg > 0.0) || !(p.range_tail_m > 0.0) ||
      !std::isfinite(p.azimuth_smear_db) || !std::isfinite(p.range_tail_db))
    bad("azimuth_smear_deg/range_tail_m", "must be positive (levels finite)");
  if (!(p.range_lobe_m > 0.0) || !(p.range_skirt_m > 0.0))
    bad("range_lobe_m/range_skirt_m", "must be positive");
  if (!(p.range_lobe_m / p.range_resolution_m < 64.0) ||
      !(p.range_skirt_m / p.range_resolution_m < 64.0))
    bad("range_lobe_m/range_skirt_m", "must be below 64 bins");
  if (!std::isfinite(p.reference_byte) || !std::isfinite(p.range_exponent) ||
      !std::isfinite(p.beam_sidelobe_db) || !std::isfinite(p.range_skirt_db) ||
      !std::isfinite(p.scatterer_spread_db) || !std::isfinite(p.ghost_threshold_byte) ||
      !std::isfinite(p.ghost_attenuation_db) || !std::isfinite(p.doppler_beta_s))
    bad("reference_byte/range_exponent/...", "must be finite");
  if (!std::isfinite(p.rolloff_start_m) || !(p.rolloff_db_per_10m >= 0.0))
    bad("rolloff_start_m/rolloff_db_per_10m", "must be finite and >= 0");
  if (!(p.wall_scatterer_spacing_m >= 0.01)) bad("wall_scatterer_spacing_m", "must be >= 0.01");
  if (!(p.interference_probability >= 0.0 && p.interference_probability <= 1.0))
    bad("interference_probability", "must be in [0, 1]");
  if (!(p.interference_max_byte >= p.interference_min_byte))
    bad("interference_max_byte", "must be >= min");
  if (!(p.max_range_m >= 0.0)) bad("max_range_m", "must be >= 0");
  const auto check_knots = [&](const std::vector<noise_knot>& knots, const char* field) {
    for (std::size_t k = 0; k < knots.size(); ++k) {
      if (!std::isfinite(knots[k].level_byte) || !std::isfinite(knots[k].range_m) ||
          (k > 0 && !(knots[k].range_m > knots[k - 1].range_m)))
        throw input_error("sensor_profile(" + p.name + ")." + field + "[" + std::to_string(k) + "]",
                          "ranges must increase and levels be finite");
    }
  };
  check_knots(p.noise_floor, "noise_floor");
  check_knots(p.clutter_floor, "clutter_floor");
  if (!(p.clutter_spread_db >= 0.0 && p.clutter_spread_db <= 40.0))
    bad("clutter_spread_db", "must be in [0, 40]");
  if (!(p.clutter_cell_m >= 0.1) || !std::isfinite(p.clutter_cell_m))
    bad("clutter_cell_m", "must be >= 0.1");
  if (!(p.noise_azimuth_spread_db >= 0.0 && p.noise_azimuth_spread_db <= 20.0))
    bad("noise_azimuth_spread_db", "must be in [0, 20]");
  if (!(p.noise_correlation_m >= 0.0) || !(p.noise_correlation_m / p.range_resolution_m < 64.0))
    bad("noise_correlation_m", "must be >= 0 and below 64 bins");
  if (!(p.saturation_byte == 0.0 || (p.saturation_byte >= 20.0 && p.saturation_byte <= 255.0)))
    bad("saturation_byte", "must be 0 (none) or in [20, 255]");
  for (std::size_t k = 0; k < p.vehicle_returns.size(); ++k) {
    const auto& v = p.vehicle_returns[k];
    if (!std::isfinite(v.from_deg) || !std::isfinite(v.to_deg) || !(v.to_deg > v.from_deg) ||
        !(v.range_m > 0.0) || !std::isfinite(v.range_m) || !std::isfinite(v.level_byte))
      throw input_error("sensor_profile(" + p.name + ").vehicle_returns[" + std::to_string(k) + "]",
                        "needs from_deg < to_deg, range_m > 0 and a finite level_byte");
  }
}

/// Oxford RobotCar (CTS350-X) like profile: 0.0432 m x 3768 bins, no range offset. This is
/// the profile calibrated against the real oxford_tiny scans (docs/simulator.md).
[[nodiscard]] inline sensor_profile profile_oxford() {
  sensor_profile p;
  p.name = "oxford";
  p.bin_count = 3768;
  p.range_resolution_m = 0.0432;
  p.range_offset_m = 0.0;
  // Calibrated with `sim_statistics --dataset sim-oxford --real oxford_tiny` (docs/simulator.md):
  // a quieter 2-15 m floor. No vehicle return: Oxford's 2-5 m band is quiet (p99 44 bytes).
  p.noise_floor = {{0.0, 44.0}, {1.5, 30.0}, {2.5, 6.0},   {8.0, 6.0},  {15.0, 7.5},
                   {30.0, 9.0}, {60.0, 9.5}, {120.0, 7.2}, {200.0, 7.2}};
  // The 11 scans' noise is correlated along range (byte autocorrelation at lags 1 / 6 / 12 bins,
  // 80-140 m: 0.96 / 0.56 / 0.29; independent speckle gave far less): a 0.25 m window fits
  // lags 1-6 in 20-140 m best (docs/simulator.md, "Range correlation").
  p.noise_correlation_m = 0.25;
  return p;
}

namespace detail {
/// What both Boreas firmwares share: 3360 bins, -0.31 m range offset, no flag bytes.
[[nodiscard]] inline sensor_profile boreas_profile(std::string name, double resolution_m) {
  sensor_profile p;
  p.name = std::move(name);
  p.bin_count = 3360;
  p.range_resolution_m = resolution_m;
  p.range_offset_m = -0.31;
  p.flag_value = 0;
  return p;
}
}  // namespace detail

/// Boreas CIR204 firmware before 2021-09-21 (paper dataset F1): 0.0596 m x 3360 bins,
/// offset -0.31 m, uneven azimuth spacing, a lower noise floor than F2 (band medians 15-24
/// bytes in 2-80 m against F2's 37-56, so that BFAR's static 0.15 = 38 bytes sits above most
/// of the floor, as the paper's F1 preset implies) and coarser, more diffuse returns (range
/// lobe 0.65 m against 0.3 m), with weaker targets than F2 (reference byte 84). No real F1
/// scan is available: levels follow the paper (F1's lower floor, Fig. A) and Table I's point
/// counts (docs/simulator.md says which are met).
[[nodiscard]] inline sensor_profile profile_f1() {
  sensor_profile p = detail::boreas_profile("F1", 0.0596);
  p.encoder_wobble_counts = 1.5;
  // Calibrated to Table I's F1 point counts with `sim_statistics --dataset sim-F1 --points
  // --profile-json` (docs/simulator.md, "F1 calibration"): diffuse returns (0.65 m range lobe,
  // 11 bins), a floor 4.5 bytes below the session-6 F1 floor, targets with an 8 dB spread, and a
  // steeper range law (r^-1.7) than the other profiles.
  p.reference_byte = 84.0;
  p.scatterer_spread_db = 8.0;
  p.range_lobe_m = 0.65;
  p.range_exponent = 1.7;
  p.noise_floor = {{0.0, 57.5},  {1.0, 42.5}, {2.0, 15.5},  {6.0, 13.5},
                   {30.0, 11.5}, {60.0, 9.5}, {120.0, 6.5}, {200.0, 4.5}};
  p.clutter_floor = {{2.0, 5.5},   {8.0, 9.5},   {11.0, 21.5}, {20.0, 19.5},
                     {30.0, 13.5}, {60.0, 11.5}, {120.0, -0.5}};
  p.clutter_spread_db = 8.0;
  p.clutter_cell_m = 4.0;
  p.noise_azimuth_spread_db = 1.0;
  p.vehicle_returns = {{160.0, 200.0, 1.4, 95.0}};
  p.saturation_byte = 160.0;
  // Independent speckle per bin (noise_correlation_m = 0): the real sensors' 5.75-bin
  // correlation (0.343 m here) gave 10 of 13 point counts, but IS lost sim-F1-test-2-autumn
  // in the study (16.9 % KITTI; docs/simulator.md, "Range correlation").
  return p;
}

/// Boreas firmware after 2021-09-21 (paper dataset F2): 0.04381 m x 3360 bins, offset
/// -0.31 m, higher and wider noise floor. Calibrated against the real newer-firmware scan
/// (../shared/data/boreas_rt_frame) with `sim_statistics` (docs/simulator.md): thermal floor
/// ~27 bytes, strong patchy ground clutter peaking at 10-20 m, strong vehicle returns within
/// 4 m behind and beside the sensor, a heavier tail of target strengths, compression near 160.
[[nodiscard]] inline sensor_profile profile_f2() {
  sensor_profile p = detail::boreas_profile("F2", 0.04381);
  p.reference_byte = 116.0;
  p.scatterer_spread_db = 8.0;
  p.noise_floor = {{0.0, 84.0},  {1.0, 70.0},   {2.0, 40.0},  {4.0, 30.0},
                   {60.0, 27.0}, {120.0, 24.0}, {200.0, 22.0}};
  p.clutter_floor = {{2.0, 30.0},  {8.0, 38.0},  {11.0, 70.0}, {20.0, 68.0},  {30.0, 50.0},
                     {40.0, 45.0}, {60.0, 45.0}, {80.0, 38.0}, {120.0, 28.0}, {150.0, 23.0}};
  p.clutter_spread_db = 24.0;
  p.clutter_cell_m = 4.0;
  p.noise_azimuth_spread_db = 1.0;
  // Inside the paper's 2 m gate: sensor-fixed returns the extractors keep make odometry
  // believe the vehicle stands still (54 % KITTI error on test-0 with them at 2.1-3.8 m).
  p.vehicle_returns = {{130.0, 230.0, 1.4, 140.0},
                       {40.0, 95.0, 1.4, 130.0},
                       {265.0, 320.0, 1.4, 130.0},
                       {95.0, 135.0, 1.4, 125.0},
                       {225.0, 265.0, 1.4, 125.0}};
  p.saturation_byte = 160.0;
  // The real scan's noise is correlated along range (byte autocorrelation at lags 1 / 6 / 12
  // bins, 80-140 m: 0.97 / 0.58 / 0.32; independent speckle gave 0.56 / 0.51 / 0.44, a white
  // part plus the clutter field): a 0.25 m window fits lags 1-6 in 20-140 m best.
  p.noise_correlation_m = 0.25;
  return p;
}

/// A preset by name: "F1", "F2" or "oxford" (case-sensitive).
[[nodiscard]] inline sensor_profile profile_by_name(std::string_view name) {
  if (name == "F1") return profile_f1();
  if (name == "F2") return profile_f2();
  if (name == "oxford") return profile_oxford();
  throw input_error("sensor profile name",
                    "unknown profile '" + std::string(name) + "' (known: F1, F2, oxford)");
}

}  // namespace radar_extract::sim
