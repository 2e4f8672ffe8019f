// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <radar_extract/parameter.hpp>

namespace radar_extract::odometry {

/// Robust loss on the point-to-point distance (applied as IRLS weights per point).
enum class robust_loss { l2, cauchy, huber };

/// @brief Which points take part and how each finds its map point: the range filter, the
/// placing of points in time (motion compensation, Doppler), the gate, the robust loss and
/// the second scan's coarse search.
struct association_settings {
  double min_range_m = 2.0;          ///< points nearer are dropped
  double max_range_m = 200.0;        ///< points farther are dropped
  bool motion_compensation = true;   ///< false: every point uses the pose at mid-scan
  double doppler_beta = 0.0;         ///< range += beta * (ray . v): 0 turns the correction off
  double max_pair_distance_m = 5.0;  ///< association gate
  robust_loss loss = robust_loss::cauchy;
  double loss_scale_m = 1.0;  ///< Cauchy / Huber k
  /// The second scan has no velocity to extrapolate: search translations within this radius
  /// (and headings within `initial_search_rad`) for the best overlap first; 0 turns it off.
  double initial_search_m = 8.0;
  double initial_search_rad = 0.1;  ///< heading half-range of that search
  /// Merge the returns of one target smeared over neighbouring azimuth rows into one point at
  /// the smear's centre before anything else (`detail::desmear_azimuth`), so the scan and the
  /// map both hold a target by its centre, not by one end of its arc.
  bool desmear_azimuth = false;
  double desmear_range_m = 0.5;   ///< returns of neighbouring rows this close in range merge
  double desmear_span_deg = 3.0;  ///< an arc spanning more bearing is cut into pieces
  /// Whiten each match's residual by the beam model of both points (`beam_whitening`): along
  /// the ray about a range bin, across it the beam's main lobe, so a return's position within
  /// its beam weighs less than its range. The sensor's numbers are not in the point cloud: the
  /// `odometry` program fills `beam_width_deg` and `beam_range_sigma_m` from the dataset's
  /// sensor when they are 0.
  bool beam_covariance = false;
  double beam_width_deg = 0.0;      ///< two-way -3 dB azimuth beam width (0: not known)
  double beam_range_sigma_m = 0.0;  ///< sigma along the ray (0: not known)
  double beam_floor_m = 1.0;        ///< isotropic sigma added to each pair's covariance
  /// false: each pair's information scaled to trace 2 (shape only); true: in units of the
  /// floor (a pair at the floor alone weighs 1, the rest less)
  bool beam_absolute = false;

  /// The coarse search visits (2 r / half a voxel)^2 translations: at most 32 m and at most
  /// 32 voxels (8 m with 0.25 m voxels, ~5 s); 0.3 rad of heading (61 steps).
  static constexpr double max_initial_search_m = 32.0;
  static constexpr double max_initial_search_voxels = 32.0;
  static constexpr double max_initial_search_rad = 0.3;
  /// A nearest-neighbour query walks up to (2 gate / voxel)^2 voxels: at most 50 m and at
  /// most 100 voxels.
  static constexpr double max_pair_distance_limit_m = 50.0;
  static constexpr double max_pair_distance_voxels = 100.0;

  /// The text parameters (`--param icp.KEY`, Python keywords), with their ranges. The bounds
  /// in voxels depend on the map's voxel: ct_icp_settings::validate checks them.
  [[nodiscard]] static parameter_table<association_settings> parameters() {
    using s = association_settings;
    return {
        real_parameter<s>("min_range_m", "points nearer are dropped (m)", &s::min_range_m,
                          non_negative),
        real_parameter<s>("max_range_m", "points farther are dropped (m)", &s::max_range_m,
                          positive),
        flag_parameter<s>("motion_compensation",
                          "place each point with the pose at its azimuth's time",
                          &s::motion_compensation),
        real_parameter<s>("doppler_beta", "range += beta * (ray . v); 0: off", &s::doppler_beta),
        real_parameter<s>("max_pair_distance_m", "association gate (m)", &s::max_pair_distance_m,
                          {.min = 1e-3, .max = max_pair_distance_limit_m}),
        choice_parameter<s>("loss", "robust loss on the point-to-point distance", &s::loss,
                            {{"l2", robust_loss::l2},
                             {"cauchy", robust_loss::cauchy},
                             {"huber", robust_loss::huber}}),
        real_parameter<s>("loss_scale_m", "Cauchy / Huber k (m)", &s::loss_scale_m, positive),
        real_parameter<s>("initial_search_m", "second scan: overlap search radius (m); 0: off",
                          &s::initial_search_m, {.min = 0.0, .max = max_initial_search_m}),
        real_parameter<s>("initial_search_rad", "heading half-range of that search (rad)",
                          &s::initial_search_rad, {.min = 0.0, .max = max_initial_search_rad}),
        flag_parameter<s>("desmear_azimuth",
                          "merge a target's returns of neighbouring azimuths into its centre",
                          &s::desmear_azimuth),
        real_parameter<s>("desmear_range_m", "de-smear: range tolerance between rows (m)",
                          &s::desmear_range_m, {.min = 0.0, .max = 100.0}),
        real_parameter<s>("desmear_span_deg", "de-smear: widest arc merged into one point (deg)",
                          &s::desmear_span_deg, {.min = 0.0, .max = 90.0}),
        flag_parameter<s>("beam_covariance",
                          "whiten each match by the beam's shape (range bin along the ray, "
                          "main lobe across)",
                          &s::beam_covariance),
        real_parameter<s>("beam_width_deg",
                          "beam model: two-way -3 dB beam width (deg); 0: the sensor's",
                          &s::beam_width_deg, {.min = 0.0, .max = 30.0}),
        real_parameter<s>("beam_range_sigma_m",
                          "beam model: sigma along the ray (m); 0: the sensor's range bin",
                          &s::beam_range_sigma_m, {.min = 0.0, .max = 10.0}),
        real_parameter<s>("beam_floor_m", "beam model: isotropic sigma added per pair (m)",
                          &s::beam_floor_m, {.min = 0.0, .max = 10.0}),
        flag_parameter<s>("beam_absolute",
                          "beam model: weights in units of the floor (else trace 2 per pair)",
                          &s::beam_absolute),
    };
  }
};

}  // namespace radar_extract::odometry
