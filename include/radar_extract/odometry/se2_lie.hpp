// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>

#include <Eigen/Core>

#include <radar_extract/se2.hpp>

/// @file
/// SE(2) closed forms, templated on the scalar so Ceres Jets flow through them.
/// Conventions (robotics style, see docs/odometry.md): a pose vector is (x, y, theta) of
/// `T_world_body`; a twist / se(2) vector is xi = (rho_x, rho_y, theta). Small-angle branches
/// (|theta| < 1e-2, Taylor series to sixth order) keep values and Jet derivatives finite and
/// accurate at zero rotation, where the closed forms divide 0 by 0.

namespace radar_extract::odometry {

/// A 3-vector of scalar T: a pose (x, y, theta) or an se(2) vector (rho_x, rho_y, theta).
template <class T>
using vec3 = Eigen::Matrix<T, 3, 1>;
/// A 2-vector of scalar T.
template <class T>
using vec2 = Eigen::Matrix<T, 2, 1>;
/// A 3x3 matrix of scalar T.
template <class T>
using mat3 = Eigen::Matrix<T, 3, 3>;

namespace detail {

/// Below this |theta| the series replace the closed forms.
inline constexpr double small_angle = 1e-2;

/// The four SE(2) coefficient functions of theta:
/// A = sin/t, B = (1-cos)/t, C = (1-cos)/t^2, D = (t-sin)/t^2.
template <class T>
struct se2_coefficients {
  T a, b, c, d;
};

template <class T>
se2_coefficients<T> coefficients(const T& t) {
  using std::abs;
  using std::cos;
  using std::sin;
  if (abs(t) < T(small_angle)) {
    const T t2 = t * t;
    const T t4 = t2 * t2;
    return {T(1.0) - t2 / T(6.0) + t4 / T(120.0) - t4 * t2 / T(5040.0),
            t / T(2.0) - t * t2 / T(24.0) + t * t4 / T(720.0),
            T(0.5) - t2 / T(24.0) + t4 / T(720.0),
            t / T(6.0) - t * t2 / T(120.0) + t * t4 / T(5040.0)};
  }
  const T s = sin(t), c = cos(t);
  return {s / t, (T(1.0) - c) / t, (T(1.0) - c) / (t * t), (t - s) / (t * t)};
}

/// (t/2) cot(t/2), the diagonal of Gamma1^-1.
template <class T>
T half_cot(const T& t) {
  using std::abs;
  using std::cos;
  using std::sin;
  if (abs(t) < T(small_angle)) {
    const T t2 = t * t;
    return T(1.0) - t2 / T(12.0) - t2 * t2 / T(720.0) - t2 * t2 * t2 / T(30240.0);
  }
  const T h = t / T(2.0);
  return h * cos(h) / sin(h);
}

}  // namespace detail

/// Wraps an angle to (-pi, pi], for any scalar (atan2 keeps Jet derivatives intact).
template <class T>
[[nodiscard]] T wrap(const T& a) {
  using std::atan2;
  using std::cos;
  using std::sin;
  return atan2(sin(a), cos(a));
}

/// exp: se(2) vector -> pose (x, y, theta): R = rot(theta), t = Gamma1(theta) rho.
template <class T>
[[nodiscard]] vec3<T> se2_exp(const vec3<T>& xi) {
  const auto k = detail::coefficients(xi[2]);
  return {k.a * xi[0] - k.b * xi[1], k.b * xi[0] + k.a * xi[1], xi[2]};
}

/// log: pose -> se(2) vector, theta wrapped to (-pi, pi], rho = Gamma1^-1 t.
template <class T>
[[nodiscard]] vec3<T> se2_log(const vec3<T>& pose) {
  const T th = wrap(pose[2]);
  const T a = detail::half_cot(th);
  const T b = th / T(2.0);
  return {a * pose[0] + b * pose[1], -b * pose[0] + a * pose[1], th};
}

/// Composition a * b (apply b first). Angles are not wrapped (Jets stay smooth).
template <class T>
[[nodiscard]] vec3<T> se2_compose(const vec3<T>& a, const vec3<T>& b) {
  using std::cos;
  using std::sin;
  const T c = cos(a[2]), s = sin(a[2]);
  return {a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2]};
}

/// Inverse of a pose.
template <class T>
[[nodiscard]] vec3<T> se2_inverse(const vec3<T>& a) {
  using std::cos;
  using std::sin;
  const T c = cos(a[2]), s = sin(a[2]);
  return {-(c * a[0] + s * a[1]), s * a[0] - c * a[1], -a[2]};
}

/// a^-1 * b: pose b expressed in frame a.
template <class T>
[[nodiscard]] vec3<T> se2_between(const vec3<T>& a, const vec3<T>& b) {
  using std::cos;
  using std::sin;
  const T c = cos(a[2]), s = sin(a[2]);
  const T dx = b[0] - a[0], dy = b[1] - a[1];
  return {c * dx + s * dy, -s * dx + c * dy, b[2] - a[2]};
}

/// Maps a point by a pose.
template <class T, class P>
[[nodiscard]] vec2<T> se2_apply(const vec3<T>& pose, const P& px, const P& py) {
  using std::cos;
  using std::sin;
  const T c = cos(pose[2]), s = sin(pose[2]);
  return {pose[0] + c * T(px) - s * T(py), pose[1] + s * T(px) + c * T(py)};
}

/// Left Jacobian J_l(xi) = [[Gamma1, -S Gamma2 rho], [0, 1]]: exp(xi + d) ~ exp(J_l d) exp(xi).
template <class T>
[[nodiscard]] mat3<T> se2_left_jacobian(const vec3<T>& xi) {
  const auto k = detail::coefficients(xi[2]);
  mat3<T> j;
  j << k.a, -k.b, k.d * xi[0] + k.c * xi[1], k.b, k.a, -k.c * xi[0] + k.d * xi[1], T(0.0), T(0.0),
      T(1.0);
  return j;
}

/// Inverse left Jacobian [[Gamma1^-1, Gamma1^-1 S Gamma2 rho], [0, 1]] in closed form.
template <class T>
[[nodiscard]] mat3<T> se2_left_jacobian_inverse(const vec3<T>& xi) {
  const auto k = detail::coefficients(xi[2]);
  const T a = detail::half_cot(xi[2]);
  const T b = xi[2] / T(2.0);
  // c = -S Gamma2 rho is J_l's third column; the inverse's is -Gamma1^-1 c.
  const T c0 = k.d * xi[0] + k.c * xi[1];
  const T c1 = -k.c * xi[0] + k.d * xi[1];
  mat3<T> j;
  j << a, b, -(a * c0 + b * c1), -b, a, -(-b * c0 + a * c1), T(0.0), T(0.0), T(1.0);
  return j;
}

/// Right Jacobian J_r(xi) = J_l(-xi): exp(xi + d) ~ exp(xi) exp(J_r d).
template <class T>
[[nodiscard]] mat3<T> se2_right_jacobian(const vec3<T>& xi) {
  return se2_left_jacobian<T>(-xi);
}

/// Inverse right Jacobian J_r^-1(xi) = J_l^-1(-xi).
template <class T>
[[nodiscard]] mat3<T> se2_right_jacobian_inverse(const vec3<T>& xi) {
  return se2_left_jacobian_inverse<T>(-xi);
}

/// Converts the vocabulary pose to a pose vector.
[[nodiscard]] inline vec3<double> to_vec(const se2& p) noexcept { return {p.x, p.y, p.theta}; }

/// Converts a pose vector to the vocabulary pose (angle wrapped).
[[nodiscard]] inline se2 to_se2(const vec3<double>& p) noexcept {
  return {p[0], p[1], wrap_angle(p[2])};
}

}  // namespace radar_extract::odometry
