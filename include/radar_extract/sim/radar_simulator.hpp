// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include <radar_extract/error.hpp>
#include <radar_extract/polar_scan.hpp>
#include <radar_extract/se2.hpp>
#include <radar_extract/sim/detail/correlated_speckle.hpp>
#include <radar_extract/sim/detail/occluder_grid.hpp>
#include <radar_extract/sim/detail/receiver_compression.hpp>
#include <radar_extract/sim/detail/tables.hpp>
#include <radar_extract/sim/random.hpp>
#include <radar_extract/sim/scene.hpp>
#include <radar_extract/sim/sensor_profile.hpp>
#include <radar_extract/sim/trajectory.hpp>

namespace radar_extract::sim {

/// @brief The spinning FMCW radar model. Built once per scene and sensor profile (it compiles
/// the scene into point scatterers and an occlusion grid); `simulate()` then renders any scan
/// of any trajectory. Each azimuth is rendered from the sensor pose at that azimuth's own
/// timestamp, so motion distortion is real. Output depends only on (scene, profile, seed,
/// trajectory, scan index, start time): same inputs, same bytes.
class radar_simulator {
 public:
  /// Sub-rays per azimuth used for occlusion.
  static constexpr int occlusion_subrays = 4;

  radar_simulator(const sim::scene& world, sensor_profile profile, std::uint64_t seed)
      : profile_(std::move(profile)), seed_(seed), boxes_(world.boxes) {
    validate(profile_);
    validate(world);
    compile_static(world);
    build_tables();
  }

  [[nodiscard]] const sensor_profile& profile() const noexcept { return profile_; }
  [[nodiscard]] std::uint64_t seed() const noexcept { return seed_; }
  [[nodiscard]] std::size_t static_scatterer_count() const noexcept { return scatterers_.size(); }

  /// Timestamp (µs) of azimuth `a` of the scan that starts at `start_us`.
  [[nodiscard]] std::int64_t azimuth_time_us(std::int64_t start_us, std::size_t a) const noexcept {
    return start_us + static_cast<std::int64_t>(
                          std::llround(static_cast<double>(a) * profile_.period_s() * 1e6 /
                                       static_cast<double>(profile_.azimuth_count)));
  }
  /// Encoder count of azimuth `a` (even spacing plus the optional wobble).
  [[nodiscard]] std::uint16_t encoder_of(std::size_t a) const noexcept {
    const double n = static_cast<double>(profile_.azimuth_count);
    const double e = static_cast<double>(profile_.encoder_size);
    const double ai = static_cast<double>(a);
    double c = ai * e / n + profile_.encoder_wobble_counts *
                                std::sin(2.0 * std::numbers::pi * ai / n * 3.0 + 0.4);
    c = std::fmod(std::fmod(std::round(c), e) + e, e);
    return static_cast<std::uint16_t>(c);
  }

  /// Renders scan number `scan_index` of `path`, starting at `start_us`, into `out` (resized
  /// as needed). The scan's timestamp is that of azimuth floor(M/2)-1 (Boreas convention).
  void simulate(const trajectory& path, std::int64_t start_us, std::uint64_t scan_index,
                polar_scan<std::uint8_t>& out) {
    const auto& p = profile_;
    const std::size_t n_az = p.azimuth_count;
    const std::size_t n_bins = p.bin_count;
    if (out.azimuth_count() != n_az || out.bin_count() != n_bins ||
        out.range_resolution() != p.range_resolution_m || out.encoder_size() != p.encoder_size) {
      out = polar_scan<std::uint8_t>(n_az, n_bins, p.range_resolution_m, p.range_offset_m,
                                     p.encoder_size);
    }
    out.set_range_offset(p.range_offset_m);
    // Per-azimuth time, encoder angle and sensor pose.
    poses_.resize(n_az);
    cos_.resize(n_az);
    sin_.resize(n_az);
    az_.resize(n_az);
    vel_.resize(n_az);
    times_s_.resize(n_az);
    beam_x_.resize(n_az);
    beam_y_.resize(n_az);
    for (std::size_t a = 0; a < n_az; ++a) {
      const std::int64_t t = azimuth_time_us(start_us, a);
      out.timestamps_us()[a] = t;
      out.set_encoder(a, encoder_of(a));
      out.flags()[a] = p.flag_value;
      az_[a] = out.azimuths_rad()[a];
      poses_[a] = path.pose_at_us(t);
      times_s_[a] = path.seconds_of(t);
      cos_[a] = std::cos(poses_[a].theta);
      sin_[a] = std::sin(poses_[a].theta);
      beam_x_[a] = std::cos(poses_[a].theta + az_[a]);
      beam_y_[a] = std::sin(poses_[a].theta + az_[a]);
      const auto v = path.velocity_at_us(t);
      vel_[a] = Eigen::Vector2d(cos_[a], sin_[a]) * v.forward_mps;
    }
    out.set_timestamp_us(out.timestamps_us()[n_az / 2 - 1]);
    compile_dynamic();
    cast_occlusion();
    signal_.assign(n_az * n_bins, 0.0F);
    add_scatterers(scan_index);
    add_vehicle_returns(scan_index);
    smeared_ = p.azimuth_smear_db > -100.0;
    if (smeared_) smear_azimuth();
    zeros_.assign(smeared_ ? 0 : n_bins, 0.0F);
    scan_id_ = scan_index;
    sample_clutter_field();
    render_rows(scan_index, out);
  }

 private:
  struct scatterer {
    Eigen::Vector2d position;  ///< for a moving box's scatterer: at mid-scan time
    Eigen::Vector2d normal;    ///< zero for isotropic scatterers
    double strength;           ///< linear power factor (reflectivity, fixed spread)
    std::uint32_t id;
    std::int32_t mover;  ///< index of its moving box in this scan, -1 = static
  };

  /// Draws of `next_u64` per wall scatterer: a uniform and three Box-Muller normals.
  static constexpr std::uint64_t draws_per_wall_scatterer = 7;

  /// How many scatterers `add_wall_scatterers` makes of `w`.
  [[nodiscard]] std::size_t wall_scatterer_count(const wall& w) const noexcept {
    const double len = (w.b - w.a).norm();
    if (len <= 0.0) return 0;
    return static_cast<std::size_t>(std::ceil(len / profile_.wall_scatterer_spacing_m));
  }

  void add_wall_scatterers(const wall& w, std::vector<scatterer>& dst, random_stream& rng,
                           std::uint32_t& next_id, std::int32_t mover = -1) const {
    const Eigen::Vector2d e = w.b - w.a;
    const double len = e.norm();
    if (len <= 0.0) return;
    const Eigen::Vector2d u = e / len;
    const Eigen::Vector2d n(-u.y(), u.x());
    const auto count = wall_scatterer_count(w);
    const double base = std::pow(10.0, w.reflectivity_db / 10.0);
    for (std::size_t k = 0; k < count; ++k) {
      const double s = (static_cast<double>(k) + rng.uniform()) * len / static_cast<double>(count);
      const Eigen::Vector2d pos = w.a + s * u + rng.normal(0.0, w.roughness_m) * n;
      // Rough surfaces tilt their facets too.
      const double tilt = rng.normal(0.0, std::min(0.6, 3.0 * w.roughness_m));
      const Eigen::Vector2d nn = std::cos(tilt) * n + std::sin(tilt) * u;
      const double spread = std::pow(10.0, rng.normal(0.0, profile_.scatterer_spread_db) / 10.0);
      dst.push_back({pos, nn, base * spread, next_id++, mover});
    }
  }

  static std::vector<wall> box_walls(const box& b, const Eigen::Vector2d& centre) {
    const Eigen::Vector2d u(std::cos(b.heading_rad), std::sin(b.heading_rad));
    const Eigen::Vector2d n(-u.y(), u.x());
    const double l = b.length_m / 2, w = b.width_m / 2;
    const Eigen::Vector2d c[4] = {centre + l * u + w * n, centre - l * u + w * n,
                                  centre - l * u - w * n, centre + l * u - w * n};
    std::vector<wall> out;
    for (int k = 0; k < 4; ++k) out.push_back({c[k], c[(k + 1) % 4], b.reflectivity_db, 0.02});
    return out;
  }

  void compile_static(const sim::scene& world) {
    random_stream rng(hash_counters(seed_, 0xC0391E));
    std::uint32_t id = 0;
    std::vector<detail::occluder> occ;
    for (const auto& w : world.walls) {
      add_wall_scatterers(w, scatterers_, rng, id);
      if (w.occludes) occ.push_back({w.a, w.b, 0.0});
    }
    for (const auto& b : world.boxes) {
      if (b.moving()) continue;
      for (const auto& w : box_walls(b, b.centre)) {
        add_wall_scatterers(w, scatterers_, rng, id);
        occ.push_back({w.a, w.b, 0.0});
      }
    }
    for (const auto& pl : world.poles) {
      scatterers_.push_back({pl.centre, Eigen::Vector2d::Zero(),
                             std::pow(10.0, pl.reflectivity_db / 10.0), id++, -1});
      occ.push_back({pl.centre, pl.centre, pl.radius_m});
    }
    for (const auto& c : world.clusters) {
      random_stream crng(hash_counters(c.seed, 0xC1A5));
      const double base = std::pow(10.0, c.reflectivity_db / 10.0);
      for (std::uint32_t k = 0; k < c.count; ++k) {
        const double r = c.radius_m * std::sqrt(crng.uniform());
        const double phi = crng.uniform(0.0, 2.0 * std::numbers::pi);
        const double spread = std::pow(10.0, crng.normal(0.0, profile_.scatterer_spread_db) / 10.0);
        scatterers_.push_back({c.centre + r * Eigen::Vector2d(std::cos(phi), std::sin(phi)),
                               Eigen::Vector2d::Zero(), base * spread, id++, -1});
      }
    }
    dynamic_id_base_ = id;
    occluders_ = detail::occluder_grid(std::move(occ), 4.0);
    // Scatterer grid (CSR), cells of `cell_` metres.
    if (scatterers_.empty()) return;
    Eigen::Vector2d lo = scatterers_[0].position, hi = lo;
    for (const auto& s : scatterers_) {
      lo = lo.cwiseMin(s.position);
      hi = hi.cwiseMax(s.position);
    }
    grid_origin_ = lo;
    gnx_ = static_cast<int>((hi.x() - lo.x()) / cell_) + 1;
    gny_ = static_cast<int>((hi.y() - lo.y()) / cell_) + 1;
    const auto ncell = static_cast<std::size_t>(gnx_) * static_cast<std::size_t>(gny_);
    std::vector<std::uint32_t> counts(ncell + 1, 0);
    std::vector<std::size_t> cell_of(scatterers_.size());
    for (std::size_t k = 0; k < scatterers_.size(); ++k) {
      cell_of[k] = grid_cell(scatterers_[k].position);
      ++counts[cell_of[k] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) counts[c + 1] += counts[c];
    grid_start_ = counts;
    std::vector<scatterer> sorted(scatterers_.size());
    for (std::size_t k = 0; k < scatterers_.size(); ++k)
      sorted[counts[cell_of[k]]++] = scatterers_[k];
    scatterers_ = std::move(sorted);
  }

  [[nodiscard]] std::size_t grid_cell(const Eigen::Vector2d& p) const noexcept {
    const int cx = std::clamp(static_cast<int>((p.x() - grid_origin_.x()) / cell_), 0, gnx_ - 1);
    const int cy = std::clamp(static_cast<int>((p.y() - grid_origin_.y()) / cell_), 0, gny_ - 1);
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(gnx_) +
           static_cast<std::size_t>(cx);
  }

  /// Reach of the ego vehicle around the sensor (half its length): moving traffic never
  /// comes closer (a car driving through the sensor would hide the whole scene).
  static constexpr double ego_reach_m = 2.5;

  /// True if a box centred at `c` would overlap the ego vehicle at `sensor` (the box's
  /// footprint grown by the ego's reach, whatever the two headings).
  [[nodiscard]] static bool overlaps_ego(const sim::box& b, const Eigen::Vector2d& c,
                                         const Eigen::Vector2d& sensor) noexcept {
    const Eigen::Vector2d d = sensor - c;
    const double ch = std::cos(b.heading_rad), sh = std::sin(b.heading_rad);
    const double along = std::abs(ch * d.x() + sh * d.y());
    const double across = std::abs(-sh * d.x() + ch * d.y());
    return along < 0.5 * b.length_m + ego_reach_m && across < 0.5 * b.width_m + ego_reach_m;
  }

  // The moving boxes of this scan, built at mid-scan time; each azimuth then sees them where
  // they are at its own time (`mover_shift_`: displacement from the mid-scan position), so
  // traffic moves between the azimuths of one sweep. A box that would overlap the ego vehicle
  // at the start, middle or end of the sweep is left out of this scan (the generator places
  // traffic without knowing the drive).
  void compile_dynamic() {
    const std::size_t n_az = profile_.azimuth_count;
    const std::size_t mid = n_az / 2 - 1;
    const double t_s = times_s_[mid];
    dynamic_.clear();
    dynamic_occ_.clear();
    dynamic_occ_mover_.clear();
    mover_shift_.clear();
    mover_velocity_.clear();
    mover_extent_.clear();
    random_stream rng(
        hash_counters(seed_, 0xD7A, static_cast<std::uint64_t>(std::llround(t_s * 1e3))));
    std::uint32_t id = dynamic_id_base_;
    // A box out of reach for the whole sweep is not built: none of its scatterers can be
    // within range, and its edges could only block rays beyond it. Its draws and ids are
    // skipped, so the boxes that are built get the same scatterers as before.
    const Eigen::Vector2d sensor_mid(poses_[mid].x, poses_[mid].y);
    double sensor_motion = 0.0;
    for (const auto& pose : poses_)
      sensor_motion =
          std::max(sensor_motion, (Eigen::Vector2d(pose.x, pose.y) - sensor_mid).norm());
    const double reach = profile_.effective_max_range_m() + sensor_motion + 2.0;
    for (const auto& b : boxes_) {
      if (!b.moving()) continue;
      const Eigen::Vector2d c = b.centre_at(t_s);
      bool hits_ego = false;
      for (const std::size_t a : {std::size_t{0}, mid, n_az - 1})
        hits_ego = hits_ego || overlaps_ego(b, b.centre_at(times_s_[a]),
                                            Eigen::Vector2d(poses_[a].x, poses_[a].y));
      if (hits_ego) continue;
      // The centre stays on the segment [centre, centre + travel]; scatterers lie within the
      // half diagonal (plus a few roughness deviations) of it.
      const double half_diagonal = 0.5 * std::hypot(b.length_m, b.width_m) + 1.0;
      if (segment_distance(sensor_mid, b.centre, b.centre + b.travel) - half_diagonal > reach) {
        for (const auto& w : box_walls(b, c)) {
          const auto count = wall_scatterer_count(w);
          rng.skip(count * draws_per_wall_scatterer);
          id += static_cast<std::uint32_t>(count);
        }
        continue;
      }
      const auto mover = static_cast<std::int32_t>(mover_extent_.size());
      double extent = 0.0;
      for (std::size_t a = 0; a < n_az; ++a) {
        mover_shift_.push_back(b.centre_at(times_s_[a]) - c);
        mover_velocity_.push_back(b.velocity_at(times_s_[a]));
        extent = std::max(extent, mover_shift_.back().norm());
      }
      mover_extent_.push_back(extent + 0.05);
      for (const auto& w : box_walls(b, c)) {
        add_wall_scatterers(w, dynamic_, rng, id, mover);
        dynamic_occ_.push_back({w.a, w.b, 0.0});
        dynamic_occ_mover_.push_back(static_cast<std::size_t>(mover));
      }
    }
  }

  /// Distance from `p` to the segment [a, b].
  [[nodiscard]] static double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                               const Eigen::Vector2d& b) noexcept {
    const Eigen::Vector2d e = b - a;
    const double ee = e.squaredNorm();
    const double u = ee > 0.0 ? std::clamp((p - a).dot(e) / ee, 0.0, 1.0) : 0.0;
    return (a + u * e - p).norm();
  }

  void build_tables() {
    const auto& p = profile_;
    kernel_ = detail::range_kernel(p.range_lobe_m / p.range_resolution_m, p.range_skirt_db,
                                   p.range_skirt_m / p.range_resolution_m);
    // Azimuth pattern as a function of |offset| in rad, 1024 steps over the window.
    window_ = p.beam_window_deg * std::numbers::pi / 180.0;
    tan_window_ = std::tan(window_);
    const double fwhm = p.beam_width_deg * std::numbers::pi / 180.0;
    const double side = std::pow(10.0, p.beam_sidelobe_db / 10.0);
    beam_.resize(1025);
    for (std::size_t k = 0; k < beam_.size(); ++k) {
      const double off = window_ * static_cast<double>(k) / 1024.0;
      const double g = std::exp(-4.0 * std::numbers::ln2 * (off / fwhm) * (off / fwhm));
      beam_[k] = std::max(g, side * (1.0 - off / window_));
    }
    const std::size_t n = p.bin_count;
    loss_.resize(n);
    noise_.resize(n);
    clutter_.resize(n);
    const double ref = std::pow(10.0, p.reference_byte / 20.0);
    for (std::size_t j = 0; j < n; ++j) {
      const double r =
          std::max(0.5, static_cast<double>(j) * p.range_resolution_m + p.range_offset_m);
      const double rolloff_db = std::max(0.0, r - p.rolloff_start_m) * p.rolloff_db_per_10m / 10.0;
      loss_[j] = ref * std::pow(10.0 / r, p.range_exponent) * std::pow(10.0, -rolloff_db / 10.0);
      noise_[j] = static_cast<float>(std::pow(10.0, p.noise_level_byte(r) / 20.0));
      clutter_[j] = p.clutter_floor.empty()
                        ? 0.0F
                        : static_cast<float>(std::pow(10.0, level_at(p.clutter_floor, r) / 20.0));
    }
    saturation_power_ = p.saturation_byte > 0.0
                            ? static_cast<float>(std::pow(10.0, p.saturation_byte / 20.0))
                            : 0.0F;
    // The clutter field is sampled every `clutter_knot_bins_` bins (about a quarter cell).
    clutter_knot_bins_ = std::max<std::size_t>(
        4, static_cast<std::size_t>(p.clutter_cell_m / 4.0 / p.range_resolution_m));
    row_mean_.resize(row_block * n);
    knot_fraction_.resize(clutter_knot_bins_);
    const float inv_knot = 1.0F / static_cast<float>(clutter_knot_bins_);
    for (std::size_t i = 0; i < clutter_knot_bins_; ++i)
      knot_fraction_[i] = static_cast<float>(i) * inv_knot;
    // The field's mean linear factor, so that clutter_floor is the mean clutter level.
    double sum = 0.0;
    const std::size_t samples = 20000;
    for (std::size_t k = 0; k < samples; ++k) {
      const double t = static_cast<double>(k);
      sum += std::pow(
          10.0, p.clutter_spread_db / 10.0 *
                    clutter_value(t * 0.377 * p.clutter_cell_m, t * 0.0131 * p.clutter_cell_m));
    }
    field_norm_ = static_cast<double>(samples) / sum;
    tail_decay_ = static_cast<float>(std::exp(-p.range_resolution_m / p.range_tail_m));
    tail_gain_ = static_cast<float>(std::pow(10.0, p.range_tail_db / 10.0) *
                                    (1.0 - static_cast<double>(tail_decay_)));
    ghost_threshold_ = std::pow(10.0, p.ghost_threshold_byte / 20.0);
    ghost_factor_ = std::pow(10.0, -p.ghost_attenuation_db / 10.0);
    if (p.noise_correlation_m > 0.0)
      speckle_ = detail::correlated_speckle(p.noise_correlation_m / p.range_resolution_m, n,
                                            hash_counters(seed_, 0xC0BE1A7EULL));
  }

  void cast_occlusion() {
    const std::size_t n_az = profile_.azimuth_count;
    const double step = 2.0 * std::numbers::pi / static_cast<double>(n_az);
    const double max_r = profile_.effective_max_range_m();
    occ_.resize(n_az * occlusion_subrays);
    for (std::size_t a = 0; a < n_az; ++a) {
      const Eigen::Vector2d o(poses_[a].x, poses_[a].y);
      for (int s = 0; s < occlusion_subrays; ++s) {
        const double ang = poses_[a].theta + az_[a] +
                           ((static_cast<double>(s) + 0.5) / occlusion_subrays - 0.5) * step;
        const Eigen::Vector2d d(std::cos(ang), std::sin(ang));
        double t = occluders_.cast(o, d, max_r + 1.0);
        for (std::size_t k = 0; k < dynamic_occ_.size(); ++k) {
          const Eigen::Vector2d& shift = mover_shift_[dynamic_occ_mover_[k] * n_az + a];
          const detail::occluder moved{dynamic_occ_[k].a + shift, dynamic_occ_[k].b + shift,
                                       dynamic_occ_[k].radius};
          t = std::min(t, detail::ray_hit(moved, o, d));
        }
        occ_[a * occlusion_subrays + static_cast<std::size_t>(s)] = t;
      }
    }
    // Sliding maximum over the beam window plus the bearing change of far scatterers.
    const std::size_t nk = occ_.size();
    const auto w =
        static_cast<long>(std::ceil((window_ + 3.0 * step) / (step / occlusion_subrays)));
    occ_window_max_.assign(nk, 0.0);
    const long nkl = static_cast<long>(nk);
    for (std::size_t k = 0; k < nk; ++k) {
      double m = 0.0;
      for (long d = -w; d <= w; ++d) {
        long kk = static_cast<long>(k) + d;
        // Wrapped by one turn without a division (w < nk on any real sensor).
        kk = kk < 0 ? kk + nkl : (kk >= nkl ? kk - nkl : kk);
        if (kk < 0 || kk >= nkl) kk = ((kk % nkl) + nkl) % nkl;
        m = std::max(m, occ_[static_cast<std::size_t>(kk)]);
      }
      occ_window_max_[k] = m;
    }
  }

  /// Far azimuth sidelobes: exponential spread of every row into its neighbours (both ways).
  /// The forward pass (rows in increasing azimuth, after a warm-up over the last rows) writes
  /// `smear_`; the backward pass is added row by row as `render_rows` renders the rows in
  /// decreasing azimuth (`smear_backward_row`), while the row is in cache. Here only the
  /// backward accumulator is warmed up over the first rows.
  void smear_azimuth() {
    const auto& p = profile_;
    const std::size_t n_az = p.azimuth_count, n_bins = p.bin_count;
    const double step_deg = 360.0 / static_cast<double>(n_az);
    const auto decay = static_cast<float>(std::exp(-step_deg / p.azimuth_smear_deg));
    const auto gain = static_cast<float>(std::pow(10.0, p.azimuth_smear_db / 10.0));
    const std::size_t warm = std::min<std::size_t>(
        n_az, static_cast<std::size_t>(std::ceil(8.0 * p.azimuth_smear_deg / step_deg)));
    smear_decay_ = decay;
    smear_gain_ = gain;
    smear_.resize(n_az * n_bins);
    acc_.assign(n_bins, 0.0F);
    float* acc = acc_.data();
    for (std::size_t k = 0; k < n_az + warm; ++k) {
      // Rows n-warm..n-1 (warm-up), then 0..n-1.
      const std::size_t a = (k + n_az - warm) % n_az;
      const float* sig = signal_.data() + a * n_bins;
      float* sm = smear_.data() + a * n_bins;
      // Branch-free inner loops (they vectorise): write and update, or only warm up.
      if (k >= warm) {
        for (std::size_t j = 0; j < n_bins; ++j) {
          sm[j] = gain * acc[j];
          acc[j] = acc[j] * decay + sig[j] * (1.0F - decay);
        }
      } else {
        for (std::size_t j = 0; j < n_bins; ++j) acc[j] = acc[j] * decay + sig[j] * (1.0F - decay);
      }
    }
    // Backward warm-up: rows warm-1 down to 0; rows n-1 down to 0 follow in render_rows.
    back_acc_.assign(n_bins, 0.0F);
    float* back = back_acc_.data();
    for (std::size_t k = 0; k < warm; ++k) {
      const float* sig = signal_.data() + (warm - 1 - k) * n_bins;
      for (std::size_t j = 0; j < n_bins; ++j) back[j] = back[j] * decay + sig[j] * (1.0F - decay);
    }
  }

  /// The backward pass of the smear for row `a` (rows must come in decreasing order, each
  /// once, starting at n-1).
  void smear_backward_row(std::size_t a) {
    const std::size_t n_bins = profile_.bin_count;
    const float gain = smear_gain_, decay = smear_decay_;
    const float* sig = signal_.data() + a * n_bins;
    float* sm = smear_.data() + a * n_bins;
    float* back = back_acc_.data();
    for (std::size_t j = 0; j < n_bins; ++j) {
      sm[j] += gain * back[j];
      back[j] = back[j] * decay + sig[j] * (1.0F - decay);
    }
  }

  void add_one(const scatterer& s, std::uint64_t scan_index) {
    const auto& p = profile_;
    const std::size_t n_az = p.azimuth_count;
    const double n_azd = static_cast<double>(n_az);
    const double step = 2.0 * std::numbers::pi / n_azd;
    const std::size_t mid = n_az / 2 - 1;
    const double max_r = p.effective_max_range_m();
    // A moving box's scatterer is displaced per azimuth (relative to mid-scan).
    const Eigen::Vector2d* shift =
        s.mover < 0 ? nullptr : mover_shift_.data() + static_cast<std::size_t>(s.mover) * n_az;
    const Eigen::Vector2d* target_velocity =
        s.mover < 0 ? nullptr : mover_velocity_.data() + static_cast<std::size_t>(s.mover) * n_az;
    const double extent =
        motion_extent_ + (s.mover < 0 ? 0.0 : mover_extent_[static_cast<std::size_t>(s.mover)]);
    // Which azimuths can see it: bearing at mid-scan, widened by the motion during the scan.
    const Eigen::Vector2d dm = s.position - Eigen::Vector2d(poses_[mid].x, poses_[mid].y);
    const double rm = dm.norm();
    if (rm > max_r + extent || rm < 0.3) return;
    {
      // Too weak to matter anywhere in the scan, even at the speckle maximum (~9x).
      const double bin = std::clamp((rm - extent - p.range_offset_m) / p.range_resolution_m, 0.0,
                                    static_cast<double>(p.bin_count - 1));
      if (s.strength * loss_[static_cast<std::size_t>(bin)] * 9.0 < min_power_) return;
    }
    const double bm = detail::fast_atan2(-sin_[mid] * dm.x() + cos_[mid] * dm.y(),
                                         cos_[mid] * dm.x() + sin_[mid] * dm.y());
    if (rm > 4.0 * extent + 2.0) {
      // Hidden from the whole scan: behind the farthest occluder seen near its bearing.
      const double nk = static_cast<double>(occ_.size());
      const double kb = (bm < 0 ? bm + 2.0 * std::numbers::pi : bm) / (2.0 * std::numbers::pi) * nk;
      const auto k = static_cast<std::size_t>(std::clamp(kb, 0.0, nk - 1.0));
      if (rm - 2.0 * extent > occ_window_max_[k] + occlusion_tolerance_) return;
    }
    const double widen = (rm > extent ? std::asin(std::min(1.0, extent / rm)) : std::numbers::pi) +
                         rotation_extent_ + window_ + step;
    long lo = 0, hi = static_cast<long>(n_az) - 1;
    if (widen < std::numbers::pi) {
      const double centre = (bm < 0 ? bm + 2.0 * std::numbers::pi : bm) / step;
      lo = static_cast<long>(std::floor(centre - widen / step));
      hi = static_cast<long>(std::ceil(centre + widen / step));
    }
    const auto& expo = detail::exponential_table();
    const std::uint64_t speckle_base = hash_counters(seed_ ^ 0x5BEC1EULL, scan_index, s.id);
    const float* kern = nullptr;
    const int half = kernel_.half;
    // Azimuth index of `lo`, wrapped once; then stepped (no division per visit).
    const long n_azl = static_cast<long>(n_az);
    auto a = static_cast<std::size_t>(((lo % n_azl) + n_azl) % n_azl);
    for (long ai = lo; ai <= hi; ++ai, a = a + 1 == n_az ? 0 : a + 1) {
      const Eigen::Vector2d d = (shift == nullptr ? s.position : s.position + shift[a]) -
                                Eigen::Vector2d(poses_[a].x, poses_[a].y);
      // Offset from the beam axis without atan2: |offset| < window is a few degrees, where
      // atan(t) = t - t^3/3 + t^5/5 is exact to 1e-9 rad. Tested before the range (sqrt).
      const double along = beam_x_[a] * d.x() + beam_y_[a] * d.y();
      const double cross = beam_x_[a] * d.y() - beam_y_[a] * d.x();
      if (!(along > 0.0) || std::abs(cross) >= along * tan_window_) continue;
      const double r = d.norm();
      if (r > max_r || r < 0.3) continue;
      const double t = cross / along;
      const double t2 = t * t;
      const double off = t * (1.0 - t2 * (1.0 / 3.0 - t2 * 0.2));
      const double aoff = std::abs(off);
      if (aoff >= window_) continue;
      // Occlusion: the sub-ray nearest to the scatterer's bearing.
      const long k = static_cast<long>(a) * occlusion_subrays +
                     static_cast<long>(std::floor((off / step + 0.5) * occlusion_subrays));
      // k is within a few sub-rays of [0, nk): wrap by one turn, no division.
      const long nk = static_cast<long>(occ_.size());
      const long kw = k < 0 ? k + nk : (k >= nk ? k - nk : k);
      const long kk = kw >= 0 && kw < nk ? kw : ((k % nk) + nk) % nk;
      if (r > occ_[static_cast<std::size_t>(kk)] + occlusion_tolerance_) continue;
      double power = s.strength * beam_[static_cast<std::size_t>(aoff / window_ * 1024.0)];
      if (s.normal.x() != 0.0 || s.normal.y() != 0.0) {
        const double ci = std::abs(s.normal.dot(d)) / r;
        double c16 = ci * ci;
        c16 *= c16;
        c16 *= c16;
        c16 *= c16;
        power *= p.incidence_diffuse * ci + p.incidence_specular * c16;
      }
      double range = r;
      if (p.doppler_beta_s != 0.0) {
        // Closing speed: the sensor's velocity minus the target's, along the line of sight.
        const Eigen::Vector2d closing =
            target_velocity == nullptr ? vel_[a] : vel_[a] - target_velocity[a];
        range += p.doppler_beta_s * closing.dot(d) / r;
      }
      const double fb = (range - p.range_offset_m) / p.range_resolution_m;
      const double centre_bin = std::floor(fb + 0.5);
      if (centre_bin < 0.0 || centre_bin >= static_cast<double>(p.bin_count)) continue;
      power *= loss_[static_cast<std::size_t>(centre_bin)];
      if (p.speckle) {
        const std::uint64_t h = mix64(speckle_base ^ (a * 0x9E3779B97F4A7C15ULL));
        power *= static_cast<double>(expo[h >> 52U]);
      }
      if (power < min_power_) continue;
      const int phase = std::clamp(static_cast<int>((fb - centre_bin + 0.5) * kernel_.phases), 0,
                                   kernel_.phases - 1);
      kern = kernel_.at_phase(phase);
      deposit(a, static_cast<long>(centre_bin), static_cast<float>(power), kern, half);
      if (power > ghost_threshold_) {
        // Double-bounce multipath (target -> vehicle -> target): a ghost at twice the range.
        const double gb = std::floor((2.0 * range - p.range_offset_m) / p.range_resolution_m + 0.5);
        if (gb < static_cast<double>(p.bin_count))
          deposit(a, static_cast<long>(gb), static_cast<float>(power * ghost_factor_), kern, half);
      }
    }
  }

  void deposit(std::size_t a, long centre, float power, const float* kern, int half) {
    const long n = static_cast<long>(profile_.bin_count);
    float* row = signal_.data() + a * profile_.bin_count;
    const long first = std::max(0L, centre - half);
    const long last = std::min(n - 1, centre + half);
    for (long j = first; j <= last; ++j) row[j] += power * kern[j - centre + half];
  }

  void add_scatterers(std::uint64_t scan_index) {
    const std::size_t n_az = profile_.azimuth_count;
    const Eigen::Vector2d first(poses_.front().x, poses_.front().y);
    const Eigen::Vector2d last(poses_.back().x, poses_.back().y);
    motion_extent_ = (last - first).norm() + 0.05;
    rotation_extent_ = std::abs(wrap_angle(poses_.back().theta - poses_.front().theta));
    const std::size_t mid = n_az / 2 - 1;
    const Eigen::Vector2d c(poses_[mid].x, poses_[mid].y);
    const double reach = profile_.effective_max_range_m() + motion_extent_;
    if (!scatterers_.empty()) {
      const int x0 =
          std::max(0, static_cast<int>(std::floor((c.x() - reach - grid_origin_.x()) / cell_)));
      const int x1 = std::min(
          gnx_ - 1, static_cast<int>(std::floor((c.x() + reach - grid_origin_.x()) / cell_)));
      const int y0 =
          std::max(0, static_cast<int>(std::floor((c.y() - reach - grid_origin_.y()) / cell_)));
      const int y1 = std::min(
          gny_ - 1, static_cast<int>(std::floor((c.y() + reach - grid_origin_.y()) / cell_)));
      for (int cy = y0; cy <= y1; ++cy) {
        for (int cx = x0; cx <= x1; ++cx) {
          const std::size_t cell = static_cast<std::size_t>(cy) * static_cast<std::size_t>(gnx_) +
                                   static_cast<std::size_t>(cx);
          for (std::uint32_t k = grid_start_[cell]; k < grid_start_[cell + 1]; ++k)
            add_one(scatterers_[k], scan_index);
        }
      }
    }
    for (const auto& s : dynamic_) add_one(s, scan_index);
  }

  /// Sensor-fixed returns (vehicle body): one speckled return per azimuth of each sector,
  /// its strength fixed per azimuth (log-normal, the scatterer spread).
  void add_vehicle_returns(std::uint64_t scan_index) {
    const auto& p = profile_;
    const auto& expo = detail::exponential_table();
    for (std::size_t v = 0; v < p.vehicle_returns.size(); ++v) {
      const auto& vr = p.vehicle_returns[v];
      const double fb = (vr.range_m - p.range_offset_m) / p.range_resolution_m;
      const double centre_bin = std::floor(fb + 0.5);
      if (centre_bin < 0.0 || centre_bin >= static_cast<double>(p.bin_count)) continue;
      const int phase = std::clamp(static_cast<int>((fb - centre_bin + 0.5) * kernel_.phases), 0,
                                   kernel_.phases - 1);
      const double level = std::pow(10.0, vr.level_byte / 20.0);
      for (std::size_t a = 0; a < p.azimuth_count; ++a) {
        double deg = az_[a] * 180.0 / std::numbers::pi;
        deg -= 360.0 * std::floor((deg - vr.from_deg) / 360.0);
        if (deg >= vr.to_deg) continue;
        random_stream fixed(hash_counters(seed_, 0x7E41C1E, v, a));
        const double strength = std::pow(10.0, fixed.normal(0.0, p.scatterer_spread_db) / 10.0);
        const std::uint64_t h = hash_counters(seed_ ^ 0x5BEC1EULL, scan_index, 0x7E41C1E + v, a);
        const double power =
            level * strength * (p.speckle ? static_cast<double>(expo[h >> 52U]) : 1.0);
        deposit(a, static_cast<long>(centre_bin), static_cast<float>(power),
                kernel_.at_phase(phase), kernel_.half);
      }
    }
  }

  /// World-fixed value noise in [-1, 1]: uniform values on a lattice of `clutter_cell_m`,
  /// bilinearly interpolated.
  [[nodiscard]] double clutter_value(double x, double y) const noexcept {
    const double cx = x / profile_.clutter_cell_m, cy = y / profile_.clutter_cell_m;
    const double fx = std::floor(cx), fy = std::floor(cy);
    const double u = cx - fx, w = cy - fy;
    const auto ix = static_cast<std::int64_t>(fx);
    const auto iy = static_cast<std::int64_t>(fy);
    const std::int64_t i = ix - node_x0_, j = iy - node_y0_;
    if (i >= 0 && j >= 0 && i + 1 < node_nx_ && j + 1 < node_ny_) {
      // The lattice values of this scan's neighbourhood (`cache_clutter_nodes`).
      const double* n0 = clutter_nodes_.data() + j * node_nx_ + i;
      const double* n1 = n0 + node_nx_;
      const double a = n0[0] * (1.0 - u) + n0[1] * u;
      const double b = n1[0] * (1.0 - u) + n1[1] * u;
      return a * (1.0 - w) + b * w;
    }
    const double a = clutter_node(ix, iy) * (1.0 - u) + clutter_node(ix + 1, iy) * u;
    const double b = clutter_node(ix, iy + 1) * (1.0 - u) + clutter_node(ix + 1, iy + 1) * u;
    return a * (1.0 - w) + b * w;
  }

  /// The value noise at lattice node (i, j), in [-1, 1).
  [[nodiscard]] double clutter_node(std::int64_t i, std::int64_t j) const noexcept {
    return static_cast<double>(hash_counters(seed_, 0xC1077E4ULL, static_cast<std::uint64_t>(i),
                                             static_cast<std::uint64_t>(j)) >>
                               11U) *
               0x1.0p-52 -
           1.0;
  }

  /// Hashes once per scan the lattice nodes within `reach` of the scan's poses, which is
  /// every node the clutter field reads (a node is read many times per scan).
  void cache_clutter_nodes(double reach) {
    double x_lo = poses_.front().x, x_hi = x_lo, y_lo = poses_.front().y, y_hi = y_lo;
    for (const auto& pose : poses_) {
      x_lo = std::min(x_lo, pose.x);
      x_hi = std::max(x_hi, pose.x);
      y_lo = std::min(y_lo, pose.y);
      y_hi = std::max(y_hi, pose.y);
    }
    const double cell = profile_.clutter_cell_m;
    node_x0_ = static_cast<std::int64_t>(std::floor((x_lo - reach) / cell)) - 1;
    node_y0_ = static_cast<std::int64_t>(std::floor((y_lo - reach) / cell)) - 1;
    node_nx_ = static_cast<std::int64_t>(std::floor((x_hi + reach) / cell)) - node_x0_ + 3;
    node_ny_ = static_cast<std::int64_t>(std::floor((y_hi + reach) / cell)) - node_y0_ + 3;
    clutter_nodes_.resize(static_cast<std::size_t>(node_nx_ * node_ny_));
    for (std::int64_t j = 0; j < node_ny_; ++j)
      for (std::int64_t i = 0; i < node_nx_; ++i)
        clutter_nodes_[static_cast<std::size_t>(j * node_nx_ + i)] =
            clutter_node(node_x0_ + i, node_y0_ + j);
  }

  /// Per azimuth and knot (every `clutter_knot_bins_` bins): the clutter field's linear
  /// factor at that cell's world position (normalised to mean 1 over the field), and the
  /// per-azimuth receiver gain.
  void sample_clutter_field() {
    const auto& p = profile_;
    const std::size_t n_az = p.azimuth_count;
    knots_per_row_ = p.clutter_floor.empty() ? 0 : p.bin_count / clutter_knot_bins_ + 2;
    field_.resize(n_az * knots_per_row_);
    gain_.assign(n_az, 1.0F);
    if (p.noise_azimuth_spread_db > 0.0) {
      for (std::size_t a = 0; a < n_az; ++a) {
        random_stream g(hash_counters(seed_, 0x6A1, scan_id_, a));
        gain_[a] =
            static_cast<float>(std::pow(10.0, g.normal(0.0, p.noise_azimuth_spread_db) / 20.0));
      }
    }
    if (knots_per_row_ == 0) return;
    cache_clutter_nodes(static_cast<double>((knots_per_row_ - 1) * clutter_knot_bins_) *
                            p.range_resolution_m +
                        std::abs(p.range_offset_m));
    // Mean of 10^(s v / 10) for v the interpolated value noise: normalise empirically once.
    const double s_ln10 = p.clutter_spread_db / 10.0 * std::numbers::ln10;  // 10^(s v) = e^(..)
    for (std::size_t a = 0; a < n_az; ++a) {
      for (std::size_t k = 0; k < knots_per_row_; ++k) {
        const double r =
            static_cast<double>(k * clutter_knot_bins_) * p.range_resolution_m + p.range_offset_m;
        const double x = poses_[a].x + r * beam_x_[a];
        const double y = poses_[a].y + r * beam_y_[a];
        field_[a * knots_per_row_ + k] =
            static_cast<float>(std::exp(s_ln10 * clutter_value(x, y)) * field_norm_);
      }
    }
  }

  /// Rows are rendered in blocks of this many azimuths: the blooming tail is a serial
  /// recursion along range, and running the block's rows side by side hides its latency.
  static constexpr std::size_t row_block = 8;

  void render_rows(std::uint64_t scan_index, polar_scan<std::uint8_t>& out) {
    const auto& p = profile_;
    const std::size_t n_az = p.azimuth_count;
    const std::size_t n_bins = p.bin_count;
    row_mean_.resize(row_block * n_bins);
    // n_az >= 8 (validated): the last block overlaps the one before; rows rendered twice come
    // out the same (every row depends only on its own inputs). Blocks go in decreasing
    // azimuth, the order of the smear's backward pass.
    std::size_t smeared_down_to = n_az;
    const std::size_t blocks = (n_az + row_block - 1) / row_block;
    for (std::size_t bi = blocks; bi-- > 0;) {
      const std::size_t a0 = std::min(bi * row_block, n_az - row_block);
      if (smeared_) {
        while (smeared_down_to > a0) smear_backward_row(--smeared_down_to);
      }
      row_rng_.clear();
      for (std::size_t r = 0; r < row_block; ++r) {
        row_rng_.emplace_back(hash_counters(seed_, scan_index, a0 + r, 0x0015E));
        row_noise_mean(a0 + r, row_rng_[r], row_mean_.data() + r * n_bins);
      }
      add_blooming(a0);
      for (std::size_t r = 0; r < row_block; ++r)
        quantise_row(a0 + r, row_rng_[r], row_mean_.data() + r * n_bins, out.row(a0 + r).data());
    }
  }

  /// Row `a`'s noise mean per bin: thermal floor times the azimuth gain, an interference line
  /// (drawn first from the row's stream), plus the clutter field.
  void row_noise_mean(std::size_t a, random_stream& rng, float* mean) const {
    const auto& p = profile_;
    const std::size_t n_bins = p.bin_count;
    float extra = 0.0F;
    if (p.interference_probability > 0.0 && rng.uniform() < p.interference_probability) {
      const double level = rng.uniform(p.interference_min_byte, p.interference_max_byte);
      extra = static_cast<float>(std::pow(10.0, level / 20.0));
    }
    const float gain = gain_[a];
    const float* noise = noise_.data();
    if (knots_per_row_ == 0) {
      for (std::size_t j = 0; j < n_bins; ++j) mean[j] = noise[j] * gain + extra;
      return;
    }
    // Linear interpolation between the field's knots, one knot interval at a time, with the
    // knot fractions from a table (the loop vectorises).
    const float* f = field_.data() + a * knots_per_row_;
    const float* clutter = clutter_.data();
    const float* frac = knot_fraction_.data();
    for (std::size_t k = 0, j0 = 0; j0 < n_bins; ++k, j0 += clutter_knot_bins_) {
      const float f0 = f[k], df = f[k + 1] - f[k];
      const std::size_t len = std::min(n_bins - j0, clutter_knot_bins_);
      const float* nz = noise + j0;
      const float* cl = clutter + j0;
      float* m = mean + j0;
      for (std::size_t i = 0; i < len; ++i)
        m[i] = (nz[i] * gain + extra) + cl[i] * (f0 + frac[i] * df);
    }
  }

  /// Blooming: an exponential tail of earlier returns, fluctuating like noise, added to the
  /// noise mean of the block's rows (starting at azimuth `a0`), their recursions side by side.
  void add_blooming(std::size_t a0) {
    const std::size_t n_bins = profile_.bin_count;
    const float gain = tail_gain_, decay = tail_decay_;
    const float* sig = signal_.data() + a0 * n_bins;
    float* mean = row_mean_.data();
    std::array<float, row_block> tail{};
    for (std::size_t j = 0; j < n_bins; ++j) {
      for (std::size_t r = 0; r < row_block; ++r) {
        mean[r * n_bins + j] += gain * tail[r];
        tail[r] = tail[r] * decay + sig[r * n_bins + j];
      }
    }
  }

  /// Row `a`'s bytes: speckled noise mean plus the signal and its far sidelobes, receiver
  /// compression, quantisation. The powers are formed in a buffer first (that loop
  /// vectorises), then quantised.
  void quantise_row(std::size_t a, random_stream& rng, const float* mean, std::uint8_t* row) {
    const std::size_t n_bins = profile_.bin_count;
    const auto& q = detail::quantiser::instance();
    const float* sig = signal_.data() + a * n_bins;
    const float* sm = smeared_ ? smear_.data() + a * n_bins : zeros_.data();
    power_row_.resize(n_bins);
    float* power = power_row_.data();
    if (!speckle_.empty()) {
      // Speckle correlated along range: one table segment per row.
      const float* e = speckle_.row(rng.next_u64() >> 11U);
      for (std::size_t j = 0; j < n_bins; ++j) power[j] = mean[j] * e[j] + sig[j] + sm[j];
    } else {
      const auto& expo = detail::exponential_table();
      std::size_t j = 0;
      while (j < n_bins) {
        std::uint64_t bits = rng.next_u64();
        for (int k = 0; k < 5 && j < n_bins; ++k, ++j) {
          const float e = expo[static_cast<std::size_t>(bits & 0xFFFU)];
          bits >>= 12U;
          power[j] = mean[j] * e + sig[j] + sm[j];
        }
      }
    }
    if (saturation_power_ > 0.0F) detail::compress_powers(power, n_bins, saturation_power_);
    power_index_.resize(n_bins);
    q.bytes_of(power, row, n_bins, power_index_.data());
  }

  sensor_profile profile_;
  std::uint64_t seed_;
  std::vector<box> boxes_;
  std::vector<scatterer> scatterers_;
  std::vector<scatterer> dynamic_;
  std::vector<detail::occluder> dynamic_occ_;
  std::vector<std::size_t> dynamic_occ_mover_;   ///< moving box of each dynamic occluder
  std::vector<Eigen::Vector2d> mover_shift_;     ///< per (moving box, azimuth): from mid-scan
  std::vector<Eigen::Vector2d> mover_velocity_;  ///< per (moving box, azimuth)
  std::vector<double> mover_extent_;             ///< per moving box: largest shift in the scan
  std::uint32_t dynamic_id_base_ = 0;
  detail::occluder_grid occluders_;
  std::vector<std::uint32_t> grid_start_;
  Eigen::Vector2d grid_origin_{0.0, 0.0};
  double cell_ = 16.0;
  int gnx_ = 0, gny_ = 0;
  detail::range_kernel kernel_;
  detail::correlated_speckle speckle_;  ///< empty: independent speckle per bin
  std::vector<double> beam_;
  std::vector<double> loss_;
  std::vector<float> noise_;
  std::vector<float> clutter_;          ///< mean clutter power per bin (before the field)
  std::vector<float> field_;            ///< per scan: clutter field factor per (azimuth, knot)
  std::vector<float> gain_;             ///< per scan: receiver gain per azimuth
  std::vector<float> row_mean_;         ///< noise mean of one block of rows
  std::vector<random_stream> row_rng_;  ///< noise streams of one block of rows
  std::size_t clutter_knot_bins_ = 8;
  std::vector<float> knot_fraction_;  ///< i / clutter_knot_bins_, i < clutter_knot_bins_
  std::size_t knots_per_row_ = 0;
  double field_norm_ = 1.0;
  std::vector<double> clutter_nodes_;  ///< per scan: lattice values near the scan's poses
  std::int64_t node_x0_ = 0, node_y0_ = 0, node_nx_ = 0, node_ny_ = 0;
  float saturation_power_ = 0.0F;
  std::uint64_t scan_id_ = 0;
  double min_power_ = 0.05;  ///< contributions below this many counts are dropped
  double window_ = 0.0;
  double tan_window_ = 0.0;
  float tail_decay_ = 0.0F;
  float tail_gain_ = 0.0F;
  double ghost_threshold_ = 0.0;
  double ghost_factor_ = 0.0;
  double occlusion_tolerance_ = 0.3;
  double motion_extent_ = 0.0;
  double rotation_extent_ = 0.0;
  // Per-scan scratch.
  std::vector<se2> poses_;
  std::vector<double> cos_, sin_, az_, beam_x_, beam_y_, times_s_;
  std::vector<Eigen::Vector2d> vel_;
  std::vector<double> occ_;
  std::vector<double> occ_window_max_;
  std::vector<float> signal_;
  std::vector<float> smear_;
  std::vector<float> zeros_;
  bool smeared_ = false;
  std::vector<float> acc_;
  std::vector<float> back_acc_;            ///< the smear's backward accumulator
  std::vector<float> power_row_;           ///< one row's powers before quantisation
  std::vector<std::int32_t> power_index_;  ///< their quantiser indices
  float smear_gain_ = 0.0F;
  float smear_decay_ = 0.0F;
};

}  // namespace radar_extract::sim
