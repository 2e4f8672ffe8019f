// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Core>

#include <radar_extract/odometry/point_to_point_cost.hpp>

namespace radar_extract::odometry {

/// @brief Where a radar return can lie about its point: along the ray within about a range bin,
/// across it anywhere in the beam's main lobe (range x the beam's angular sigma), plus an
/// isotropic floor so that near points do not take all the anisotropy (docs/odometry.md,
/// session 18).
struct beam_model {
  double range_sigma_m = 0.0;   ///< sigma along the ray
  double beam_sigma_rad = 0.0;  ///< sigma across the ray, per metre of range
  double floor_m = 0.0;         ///< isotropic sigma added to the pair's covariance
  /// false: the information scaled to trace 2 (the plain cost's identity), only its shape
  /// kept; true: times floor^2, so a pair at the floor alone weighs as in the plain cost and
  /// every other pair less (GICP's information, in units of the floor).
  bool absolute = false;

  /// The model of a beam `width_deg` wide at -3 dB (two-way, as a sensor sheet gives it: a
  /// Gaussian main lobe of that full width at half maximum) and range sigma `range_sigma_m`.
  [[nodiscard]] static beam_model of(double width_deg, double range_sigma_m, double floor_m,
                                     bool absolute = false) {
    const double fwhm_to_sigma = 1.0 / (2.0 * std::sqrt(2.0 * std::numbers::ln2));
    return {range_sigma_m, width_deg * std::numbers::pi / 180.0 * fwhm_to_sigma, floor_m, absolute};
  }

  /// Adds the covariance of a return at `ray` (world-frame offset from the sensor) to `cov`.
  void add_point(const Eigen::Vector2d& ray, Eigen::Matrix2d& cov) const {
    const double r = ray.norm();
    if (!(r > 0.0)) return;
    const Eigen::Vector2d u = ray / r;
    const Eigen::Vector2d v(-u.y(), u.x());
    const double across = r * beam_sigma_rad;
    cov.noalias() += (range_sigma_m * range_sigma_m) * (u * u.transpose()) +
                     (across * across) * (v * v.transpose());
  }
};

/// @brief The square-root information of a scan point's residual to its map point under the
/// beam model, written into `m` (L upper triangular, L^T L = the information): the covariance
/// is the scan point's (seen from `sensor`, the sensor's world position at its azimuth time)
/// plus the map point's, taken as seen from the same place (the map's points were seen one to
/// three scans ago, a few metres away), plus floor^2 I. The information is scaled to trace 2,
/// that of the plain cost's identity (the model moves weight between the directions of a
/// match, not between matches or against the motion priors), or (`absolute`) by floor^2; either
/// way no point's weight is unbounded.
inline void beam_whitening(const beam_model& beam, const Eigen::Vector2d& sensor,
                           const Eigen::Vector2d& scan_world, const Eigen::Vector2d& map_point,
                           point_match& m) {
  Eigen::Matrix2d cov = (beam.floor_m * beam.floor_m) * Eigen::Matrix2d::Identity();
  beam.add_point(scan_world - sensor, cov);
  beam.add_point(map_point - sensor, cov);
  const double det = cov(0, 0) * cov(1, 1) - cov(0, 1) * cov(0, 1);
  if (!(det > 0.0) || !std::isfinite(det)) return;  // no model: the plain cost
  // info = cov^-1 = adj(cov) / det; scaled to trace 2 the determinant cancels.
  const double scale =
      beam.absolute ? beam.floor_m * beam.floor_m / det : 2.0 / (cov(0, 0) + cov(1, 1));
  const double ixx = scale * cov(1, 1), ixy = -scale * cov(0, 1), iyy = scale * cov(0, 0);
  m.lxx = std::sqrt(ixx);
  m.lxy = ixy / m.lxx;
  m.lyy = std::sqrt(std::max(0.0, iyy - m.lxy * m.lxy));
}

}  // namespace radar_extract::odometry
