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
  double max_range_m = 0.0;     ///< ignore the scene beyond this (0 = the last bin)

  [[nodiscard]] double period_s() const noexcept { return 1.0 / rotation_hz; }
  [[nodiscard]] double last_range_m() const noexcept {
    return static_cast<double>(bin_count) * range_resolution_m + range_offset_m;
  }
  [[nodiscard]] double effective_max_range_m() const noexcept {
    return max_range_m > 0.0 ? std::min(max_range_m, last_range_m()) : last_range_m();
  }
  /// Mean noise power (byte scale) at a range.
  [[nodiscard]] double noise_level_byte(double range_m) const noexcept {
    if (noise_floor.empty()) return 0.0;
    if (range_m <= noise_floor.front().range_m) return noise_floor.front().level_byte;
    for (std::size_t k = 1; k < noise_floor.size(); ++k) {
      if (range_m <= noise_floor[k].range_m) {
        const auto& a = noise_floor[k - 1];
        const auto& b = noise_floor[k];
        const double u = (range_m - a.range_m) / (b.range_m - a.range_m);
        return a.level_byte + u * (b.level_byte - a.level_byte);
      }
    }
    return noise_floor.back().level_byte;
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
  for (std::size_t k = 0; k < p.noise_floor.size(); ++k) {
    if (!std::isfinite(p.noise_floor[k].level_byte) || !std::isfinite(p.noise_floor[k].range_m) ||
        (k > 0 && !(p.noise_floor[k].range_m > p.noise_floor[k - 1].range_m)))
      throw input_error("sensor_profile(" + p.name + ").noise_floor[" + std::to_string(k) + "]",
                        "ranges must increase and levels be finite");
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
/// offset -0.31 m, lower noise floor, uneven azimuth spacing.
[[nodiscard]] inline sensor_profile profile_f1() {
  sensor_profile p = detail::boreas_profile("F1", 0.0596);
  p.encoder_wobble_counts = 1.5;
  // Boreas bytes sit higher than Oxford's: the paper's K-strongest floor is 63.75 (F1).
  p.reference_byte = 112.0;
  p.noise_floor = {{0.0, 70.0},  {1.5, 55.0},  {2.5, 34.0},   {6.0, 38.0},  {15.0, 42.0},
                   {30.0, 40.0}, {60.0, 37.0}, {120.0, 35.0}, {200.0, 34.0}};
  return p;
}

/// Boreas firmware after 2021-09-21 (paper dataset F2): 0.04381 m x 3360 bins, offset
/// -0.31 m, higher noise floor (the paper's K-strongest floor is 89.25).
[[nodiscard]] inline sensor_profile profile_f2() {
  sensor_profile p = detail::boreas_profile("F2", 0.04381);
  p.reference_byte = 124.0;
  p.noise_floor = {{0.0, 84.0},  {1.5, 70.0},  {2.5, 52.0},   {6.0, 58.0},  {15.0, 62.0},
                   {30.0, 60.0}, {60.0, 57.0}, {120.0, 55.0}, {200.0, 54.0}};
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
