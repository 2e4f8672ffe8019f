// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace radar_extract {

/// Wraps an angle to (-pi, pi].
[[nodiscard]] inline double wrap_angle(double a) noexcept {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

/// @brief A planar rigid transform: rotate by `theta`, then translate by (x, y).
/// `a * b` composes (apply b first); `a * p` maps a point.
struct se2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  [[nodiscard]] se2 inverse() const noexcept {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-(c * x + s * y), s * x - c * y, -theta};
  }
  [[nodiscard]] friend se2 operator*(const se2& a, const se2& b) noexcept {
    const double c = std::cos(a.theta), s = std::sin(a.theta);
    return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap_angle(a.theta + b.theta)};
  }
  [[nodiscard]] friend Eigen::Vector2d operator*(const se2& a, const Eigen::Vector2d& p) noexcept {
    const double c = std::cos(a.theta), s = std::sin(a.theta);
    return {a.x + c * p.x() - s * p.y(), a.y + s * p.x() + c * p.y()};
  }
  [[nodiscard]] Eigen::Matrix3d matrix() const noexcept {
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
    const double c = std::cos(theta), s = std::sin(theta);
    m << c, -s, x, s, c, y, 0.0, 0.0, 1.0;
    return m;
  }
  /// The SE(3) transform with this motion in the x-y plane.
  [[nodiscard]] Eigen::Isometry3d to_se3() const noexcept {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.translation() = Eigen::Vector3d(x, y, 0.0);
    return t;
  }
  /// Exact SE(2) projection of an SE(3) transform: the x-y translation and the heading of
  /// the rotated x axis in the x-y plane (yaw for any roll and pitch that keep x level).
  [[nodiscard]] static se2 from_se3(const Eigen::Isometry3d& t) noexcept {
    const Eigen::Matrix3d r = t.linear();
    return {t.translation().x(), t.translation().y(), std::atan2(r(1, 0), r(0, 0))};
  }
};

}  // namespace radar_extract
