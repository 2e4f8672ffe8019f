// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>

#include <radar_extract/odometry/gp_interpolation.hpp>
#include <radar_extract/parameter.hpp>

namespace radar_extract::odometry {

/// @brief The motion model and the priors of a window: the WNOA prior between the knots,
/// the prior on knot k (locked, a pose prior or the carried marginal) and on its twist, and
/// the priors of the bootstrap (the second scan's re-solves).
struct prior_settings {
  interpolation mode = interpolation::gp;
  /// WNOA PSD (forward, lateral, yaw). Yaw 2e-3, not vtr3's 1e-2: turns were overshot and the
  /// heading wandered on straights (sim-F2 1 km: 0.82 % KITTI instead of 1.09 %,
  /// docs/odometry.md).
  std::array<double, 3> qc = {1.0, 1e-3, 2e-3};
  /// Prior on knot k's twist around the previous window's estimate (m/s, m/s, rad/s). Tight
  /// enough to carry the velocity from scan to scan (a loose one, 5 / 5 / 1, let the twist
  /// be re-guessed from each scan alone: 5.9 % KITTI drift on sim-F2 instead of 1.2 %).
  std::array<double, 3> velocity_prior_sigma = {0.3, 0.3, 0.05};
  /// Trajectory segments per scan: 1 = knot k and knot k1 only; n > 1 adds n - 1 knots
  /// evenly spaced in time between them, each with its own pose and twist under the same
  /// WNOA prior (more freedom within the sweep; docs/odometry.md, session 11).
  int knots_per_scan = 1;
  static constexpr int max_knots_per_scan = 16;
  /// Where in the sweep the window ends (knot k1, the next window's knot k): the fraction of
  /// the span from the scan's earliest to its latest point time. 1 = the latest point (or the
  /// scan stamp, if later); below 1 the later points are extrapolated from knot k1 at
  /// constant velocity (docs/odometry.md, session 11).
  double end_knot_fraction = 1.0;
  /// true: the end knot half a rotation (the time since the previous scan's stamp) after the
  /// scan stamp, at most at the latest point, so the stamp's pose, the one reported, is
  /// interpolated mid-window between two solved knots instead of read off the locked knot k.
  /// With an Oxford stamp (the first azimuth) that is the sweep's middle (per-step heading
  /// 0.17 -> 0.10-0.12 deg); with a mid-scan stamp (simulator, Boreas) the latest point, so
  /// the trajectory is the one with false to the bit (docs/odometry.md, session 12).
  bool end_knot_centres_stamp = true;
  /// true: knot k's pose is locked (vtr3 2023); false: free under a prior of
  /// `previous_pose_sigma` around the previous window's estimate, so this scan's points can
  /// still refine it (matters when the scan stamp is the first azimuth, as on Oxford).
  bool lock_previous_pose = true;
  std::array<double, 3> previous_pose_sigma = {0.05, 0.05, 0.002};  ///< x, y [m], heading [rad]
  /// true: a sliding-window filter. After each solve knot k is marginalised out and knot k1's
  /// pose and twist keep the resulting 6x6 information; in the next window that knot is free
  /// under this joint prior, so the new scan's first azimuths can still correct it (the
  /// pose at an Oxford stamp, the first azimuth, is that knot). After a flagged scan the
  /// next window falls back to `lock_previous_pose`.
  bool marginalize_previous = false;
  double marginal_scale = 1.0;  ///< multiplies the carried information (points are correlated)
  bool bootstrap = true;        ///< re-solve the second scan after undistorting the first
  /// true: in those re-solves the end of the first scan (knot k) is free under
  /// `bootstrap_pose_sigma`, and the first scan's twist is read off where the second scan's
  /// first azimuths put it (else it is the solved twist at knot k, which averages both scans).
  bool bootstrap_free_start = false;
  std::array<double, 3> bootstrap_pose_sigma = {0.5, 0.5, 0.02};  ///< x, y [m], heading [rad]

  /// The text parameters (`--param icp.KEY`, Python keywords), with their ranges.
  [[nodiscard]] static parameter_table<prior_settings> parameters() {
    using s = prior_settings;
    return {
        choice_parameter<s>("interpolation", "pose between the knots: gp (WNOA) or cv", &s::mode,
                            {{"gp", interpolation::gp}, {"cv", interpolation::constant_velocity}}),
        array_parameter<s>("qc_forward", "WNOA PSD, forward", &s::qc, {0}, positive),
        array_parameter<s>("qc_lateral", "WNOA PSD, lateral", &s::qc, {1}, positive),
        array_parameter<s>("qc_yaw", "WNOA PSD, yaw", &s::qc, {2}, positive),
        array_parameter<s>("velocity_prior_sigma_linear",
                           "prior on knot k's twist, forward and lateral (m/s)",
                           &s::velocity_prior_sigma, {0, 1}, positive),
        array_parameter<s>("velocity_prior_sigma_yaw", "prior on knot k's yaw rate (rad/s)",
                           &s::velocity_prior_sigma, {2}, positive),
        count_parameter<s>("knots_per_scan",
                           "trajectory segments per scan (n - 1 knots inside the sweep)",
                           &s::knots_per_scan, {.min = 1, .max = max_knots_per_scan}),
        real_parameter<s>("end_knot_fraction",
                          "where in the sweep the window ends (1 = the latest point)",
                          &s::end_knot_fraction, {.min = 0.0, .max = 1.0, .min_open = true}),
        flag_parameter<s>("end_knot_centres_stamp",
                          "end knot half a rotation after the scan stamp (stamp mid-window)",
                          &s::end_knot_centres_stamp),
        flag_parameter<s>("lock_previous_pose", "knot k's pose locked (else under a prior)",
                          &s::lock_previous_pose),
        array_parameter<s>("previous_pose_sigma_xy", "that prior's x and y sigma (m)",
                           &s::previous_pose_sigma, {0, 1}, positive),
        array_parameter<s>("previous_pose_sigma_yaw", "that prior's heading sigma (rad)",
                           &s::previous_pose_sigma, {2}, positive),
        flag_parameter<s>("marginalize_previous",
                          "sliding-window filter: carry knot k1's marginal information",
                          &s::marginalize_previous),
        real_parameter<s>("marginal_scale", "multiplies the carried information",
                          &s::marginal_scale, positive),
        flag_parameter<s>("bootstrap", "re-solve the second scan after undistorting the first",
                          &s::bootstrap),
        flag_parameter<s>("bootstrap_free_start",
                          "in those re-solves the end of the first scan is free",
                          &s::bootstrap_free_start),
        array_parameter<s>("bootstrap_pose_sigma_xy", "that start's x and y sigma (m)",
                           &s::bootstrap_pose_sigma, {0, 1}, positive),
        array_parameter<s>("bootstrap_pose_sigma_yaw", "that start's heading sigma (rad)",
                           &s::bootstrap_pose_sigma, {2}, positive),
    };
  }
};

}  // namespace radar_extract::odometry
