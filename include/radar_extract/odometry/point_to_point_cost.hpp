// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include <ceres/autodiff_cost_function.h>

#include <radar_extract/odometry/gp_interpolation.hpp>
#include <radar_extract/odometry/se2_lie.hpp>

namespace radar_extract::odometry {

/// One association: a sensor-frame point, its map point (world frame), its IRLS weight and the
/// square-root information L (upper triangular, world frame) that whitens its residual: the
/// residual is sqrt_weight * L (m - T q). The identity (the default) is plain point-to-point;
/// `beam_whitening` (beam_covariance.hpp) sets it from the beam's shape.
struct point_match {
  double qx = 0.0, qy = 0.0;  ///< the scan point in the sensor frame at its azimuth time
  double mx = 0.0, my = 0.0;  ///< the matched sub-map point, world frame
  double sqrt_weight = 1.0;   ///< sqrt of the robust-loss weight (IRLS)
  double lxx = 1.0, lxy = 0.0, lyy = 1.0;  ///< L = [[lxx, lxy], [0, lyy]]

  /// L e for a world-frame error e = (ex, ey); exact (no rounding) for the identity.
  template <class T>
  [[nodiscard]] std::pair<T, T> whiten(const T& ex, const T& ey) const {
    return {lxx * ex + lxy * ey, lyy * ey};
  }
  /// Whether L is the identity (plain point-to-point).
  [[nodiscard]] bool isotropic() const noexcept { return lxx == 1.0 && lxy == 0.0 && lyy == 1.0; }
};

/// @brief Where a time falls relative to the window [t_k, t_k1] and how its pose is formed.
struct window_time {
  /// How the pose at this time is obtained.
  enum class kind {
    gp,          ///< GP interpolation between the knots
    from_newer,  ///< constant velocity from knot k1 (the constant-velocity option, or t > t_k1)
    from_older   ///< constant velocity from knot k (t < t_k)
  };
  kind how = kind::gp;
  gp_weights weights;     ///< for kind::gp
  double offset_s = 0.0;  ///< t - t_k1 (from_newer) or t - t_k (from_older)

  /// Classifies time `tau` seconds after knot k, knots `dt` apart.
  [[nodiscard]] static window_time at(double tau, double dt, interpolation mode) noexcept {
    window_time w;
    if (tau < 0.0) {
      w.how = kind::from_older;
      w.offset_s = tau;
    } else if (mode == interpolation::constant_velocity || tau > dt) {
      w.how = kind::from_newer;
      w.offset_s = tau - dt;
    } else {
      w.how = kind::gp;
      w.weights = gp_weights::at(tau, dt);
    }
    return w;
  }

  /// The pose at this time given the knots (knot k's pose is fixed data in the window).
  template <class T>
  [[nodiscard]] vec3<T> pose(const vec3<T>& pose0, const vec3<T>& vel0, const vec3<T>& pose1,
                             const vec3<T>& vel1) const {
    switch (how) {
      case kind::from_older:
        return cv_extrapolate_pose<T>(pose0, vel0, offset_s);
      case kind::from_newer:
        return cv_extrapolate_pose<T>(pose1, vel1, offset_s);
      case kind::gp:
        break;
    }
    return gp_interpolate_pose<T>(pose0, vel0, pose1, vel1, weights);
  }
};

/// @brief Point-to-point residuals of every matched point of one azimuth:
/// r_i = sqrt(w_i) L_i (m_i - T(t) q_i), with T(t) the pose interpolated at the azimuth's time.
/// The interpolation is evaluated once per azimuth, not once per point. Blocks: pose_k[3],
/// vel_k[3], pose_k1[3], vel_k1[3].
class azimuth_points_cost {
 public:
  /// @param when    the azimuth's time in the window
  /// @param matches the associations of this azimuth's points (non-empty)
  azimuth_points_cost(const window_time& when, std::vector<point_match> matches)
      : when_(when), matches_(std::move(matches)) {}

  /// Ceres residual (2 per match).
  template <class T>
  bool operator()(const T* pose0, const T* vel0, const T* pose1, const T* vel1, T* residual) const {
    const vec3<T> p0(pose0[0], pose0[1], pose0[2]);
    const vec3<T> v0(vel0[0], vel0[1], vel0[2]), p1(pose1[0], pose1[1], pose1[2]),
        v1(vel1[0], vel1[1], vel1[2]);
    const vec3<T> pose = when_.pose<T>(p0, v0, p1, v1);
    using std::cos;
    using std::sin;
    const T c = cos(pose[2]), s = sin(pose[2]);
    for (std::size_t i = 0; i < matches_.size(); ++i) {
      const point_match& m = matches_[i];
      const T wx = pose[0] + c * m.qx - s * m.qy;
      const T wy = pose[1] + s * m.qx + c * m.qy;
      const auto [rx, ry] = m.whiten<T>(m.mx - wx, m.my - wy);
      residual[2 * i] = m.sqrt_weight * rx;
      residual[2 * i + 1] = m.sqrt_weight * ry;
    }
    return true;
  }

  /// The number of residuals (2 per match).
  [[nodiscard]] int residual_count() const noexcept {
    return static_cast<int>(2 * matches_.size());
  }

  /// A Ceres cost with a dynamic residual count; Ceres takes ownership.
  [[nodiscard]] static ceres::CostFunction* make_cost(const window_time& when,
                                                      std::vector<point_match> matches) {
    auto* functor = new azimuth_points_cost(when, std::move(matches));
    return new ceres::AutoDiffCostFunction<azimuth_points_cost, ceres::DYNAMIC, 3, 3, 3, 3>(
        functor, functor->residual_count());
  }

 private:
  window_time when_;
  std::vector<point_match> matches_;
};

}  // namespace radar_extract::odometry
