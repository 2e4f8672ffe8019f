// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>
#include <ceres/jet.h>

#include <radar_extract/odometry/gp_interpolation.hpp>
#include <radar_extract/odometry/knot_jacobians.hpp>
#include <radar_extract/odometry/point_to_point_cost.hpp>
#include <radar_extract/odometry/se2_lie.hpp>

namespace radar_extract::odometry {

/// @brief The point-to-point residuals of a whole scan in one Ceres cost: the same residuals
/// as one `azimuth_points_cost` per azimuth, r_i = sqrt(w_i) L_i (m_i - T(t_a) q_i), but evaluated
/// faster. The knot terms shared by every azimuth (xi_21 = log(T_k^-1 T_k1) and
/// J_r^-1(xi_21) V_k1) are formed once per evaluation, the azimuth pose once per azimuth with
/// Jets of 12, and each point's Jacobian is chained by hand from the pose's 3x12 Jacobian
/// (no Jets per point); residual-only evaluations use plain doubles. One residual block
/// instead of one per azimuth also removes Ceres' per-block overhead.
/// Blocks: pose_k[3], vel_k[3], pose_k1[3], vel_k1[3].
class scan_points_cost final : public ceres::CostFunction {
 public:
  /// Collects the azimuths; call `add_azimuth` for each, then hand it to Ceres.
  scan_points_cost() {
    mutable_parameter_block_sizes()->assign({3, 3, 3, 3});
    set_num_residuals(0);
  }

  /// Adds one azimuth's matched points (nothing is added for an empty list).
  void add_azimuth(const window_time& when, const std::vector<point_match>& matches) {
    if (matches.empty()) return;
    groups_.push_back({when, matches_.size(), matches_.size() + matches.size()});
    matches_.insert(matches_.end(), matches.begin(), matches.end());
    for (const point_match& m : matches) isotropic_ = isotropic_ && m.isotropic();
    set_num_residuals(static_cast<int>(2 * matches_.size()));
  }

  /// Number of matched points.
  [[nodiscard]] std::size_t size() const noexcept { return matches_.size(); }

  /// The squared norm r^T r of the residuals at `parameters`.
  [[nodiscard]] double squared_norm(double const* const* parameters) const {
    std::vector<double>& r = scratch_;
    r.resize(2 * matches_.size());
    evaluate_values(parameters, r.data());
    double rr = 0.0;
    for (double v : r) rr += v * v;
    return rr;
  }

  /// The Gauss-Newton normal equations at `parameters` over the 12 parameters
  /// [pose_k, vel_k, pose_k1, vel_k1]: h = J^T J, g = J^T r, and r^T r, without forming J.
  /// Per azimuth the points' 2x3 Jacobians in pose space are summed into a 3x3 block, then
  /// chained once through the azimuth pose's 3x12 Jacobian.
  void normal_equations(double const* const* parameters, Eigen::Matrix<double, 12, 12>& h,
                        Eigen::Matrix<double, 12, 1>& g, double& rr) const {
    const auto [p0, v0, p1, v1] = seeded_knots(parameters);
    h.setZero();
    g.setZero();
    rr = 0.0;
    const shared_terms<jet> shared = shared_of(p0, p1, v1);
    for (const group& gr : groups_) {
      const vec3<jet> pose = pose_of(gr.when, p0, v0, p1, v1, shared);
      const double c = std::cos(pose[2].a), s = std::sin(pose[2].a);
      Eigen::Matrix3d hp = Eigen::Matrix3d::Zero();
      Eigen::Vector3d gp = Eigen::Vector3d::Zero();
      if (isotropic_)
        accumulate<true>(gr, pose[0].a, pose[1].a, c, s, hp, gp, rr);
      else
        accumulate<false>(gr, pose[0].a, pose[1].a, c, s, hp, gp, rr);
      hp(1, 0) = hp(0, 1);
      hp(2, 0) = hp(0, 2);
      hp(2, 1) = hp(1, 2);
      Eigen::Matrix<double, 3, 12> jp;
      for (int k = 0; k < 3; ++k) jp.row(k) = pose[k].v.transpose();
      // Coefficient-based products: for these fixed sizes Eigen would otherwise take its
      // blocked GEMM path (12x12 with depth 3), which cost ~30 % of this function.
      const Eigen::Matrix<double, 12, 3> jt_hp = jp.transpose().lazyProduct(hp);
      h.noalias() += jt_hp.lazyProduct(jp);
      g.noalias() += jp.transpose() * gp;
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!wants_knot_jacobians(jacobians)) {
      evaluate_values(parameters, residuals);
      return true;
    }
    const auto [p0, v0, p1, v1] = seeded_knots(parameters);
    const shared_terms<jet> shared = shared_of(p0, p1, v1);
    for (const group& g : groups_) {
      const vec3<jet> pose = pose_of(g.when, p0, v0, p1, v1, shared);
      const double c = std::cos(pose[2].a), s = std::sin(pose[2].a);
      for (std::size_t i = g.begin; i < g.end; ++i) {
        const point_match& m = matches_[i];
        const double wx = pose[0].a + c * m.qx - s * m.qy;
        const double wy = pose[1].a + s * m.qx + c * m.qy;
        const auto [rx, ry] = m.whiten(m.mx - wx, m.my - wy);
        residuals[2 * i] = m.sqrt_weight * rx;
        residuals[2 * i + 1] = m.sqrt_weight * ry;
        // d(world)/d(theta) of this point; d(world)/d(x, y) is the identity.
        const double dx_dth = -s * m.qx - c * m.qy;
        const double dy_dth = c * m.qx - s * m.qy;
        for_each_knot_jacobian(jacobians, [&](std::size_t b, double* jb) {
          for (std::size_t k = 0; k < 3; ++k) {
            const auto j = static_cast<Eigen::Index>(3 * b + k);
            const double dth = pose[2].v[j];
            const auto [jx, jy] =
                m.whiten(pose[0].v[j] + dx_dth * dth, pose[1].v[j] + dy_dth * dth);
            jb[(2 * i) * 3 + k] = -m.sqrt_weight * jx;
            jb[(2 * i + 1) * 3 + k] = -m.sqrt_weight * jy;
          }
        });
      }
    }
    return true;
  }

 private:
  struct group {
    window_time when;
    std::size_t begin = 0, end = 0;  ///< range in matches_
  };
  using jet = ceres::Jet<double, 12>;
  /// The four parameter blocks as Jets of 12, each entry seeded with its own derivative slot
  /// (pose_k 0-2, vel_k 3-5, pose_k1 6-8, vel_k1 9-11).
  struct jet_knots {
    vec3<jet> p0, v0, p1, v1;
  };
  [[nodiscard]] static jet_knots seeded_knots(double const* const* parameters) {
    jet_knots out;
    for (int k = 0; k < 3; ++k) {
      out.p0[k] = jet(parameters[0][k], k);
      out.v0[k] = jet(parameters[1][k], 3 + k);
      out.p1[k] = jet(parameters[2][k], 6 + k);
      out.v1[k] = jet(parameters[3][k], 9 + k);
    }
    return out;
  }

  template <class T>
  struct shared_terms {
    vec3<T> xi21;
    vec3<T> jinv_v1;
  };

  template <class T>
  [[nodiscard]] static shared_terms<T> shared_of(const vec3<T>& p0, const vec3<T>& p1,
                                                 const vec3<T>& v1) {
    shared_terms<T> out;
    out.xi21 = se2_log<T>(se2_between<T>(p0, p1));
    out.jinv_v1 = se2_right_jacobian_inverse<T>(out.xi21) * v1;
    return out;
  }

  // The same pose as window_time::pose (gp_interpolate_pose) with the shared terms reused.
  template <class T>
  [[nodiscard]] static vec3<T> pose_of(const window_time& when, const vec3<T>& p0,
                                       const vec3<T>& v0, const vec3<T>& p1, const vec3<T>& v1,
                                       const shared_terms<T>& shared) {
    if (when.how != window_time::kind::gp) return when.pose<T>(p0, v0, p1, v1);
    return se2_compose<T>(p0,
                          se2_exp<T>(gp_local<T>(shared.xi21, shared.jinv_v1, v0, when.weights)));
  }

  // One azimuth's pose-space sums hp = sum A^T A, gp = sum A^T e and rr, A = -sqrt(w) L [I | d],
  // d = d(world)/d(theta). `Isotropic` (every L the identity) is the plain cost's arithmetic.
  template <bool Isotropic>
  void accumulate(const group& gr, double x, double y, double c, double s, Eigen::Matrix3d& hp,
                  Eigen::Vector3d& gp, double& rr) const {
    for (std::size_t i = gr.begin; i < gr.end; ++i) {
      const point_match& m = matches_[i];
      const double w = m.sqrt_weight * m.sqrt_weight;
      const double ex = m.mx - (x + c * m.qx - s * m.qy);
      const double ey = m.my - (y + s * m.qx + c * m.qy);
      const double dx = -s * m.qx - c * m.qy, dy = c * m.qx - s * m.qy;
      if constexpr (Isotropic) {
        rr += w * (ex * ex + ey * ey);
        hp(0, 0) += w;
        hp(1, 1) += w;
        hp(0, 2) += w * dx;
        hp(1, 2) += w * dy;
        hp(2, 2) += w * (dx * dx + dy * dy);
        gp[0] -= w * ex;
        gp[1] -= w * ey;
        gp[2] -= w * (dx * ex + dy * ey);
      } else {
        // The information L^T L times w.
        const double ixx = w * m.lxx * m.lxx, ixy = w * m.lxx * m.lxy;
        const double iyy = w * (m.lxy * m.lxy + m.lyy * m.lyy);
        const double idx = ixx * dx + ixy * dy, idy = ixy * dx + iyy * dy;
        const double iex = ixx * ex + ixy * ey, iey = ixy * ex + iyy * ey;
        rr += ex * iex + ey * iey;
        hp(0, 0) += ixx;
        hp(0, 1) += ixy;
        hp(1, 1) += iyy;
        hp(0, 2) += idx;
        hp(1, 2) += idy;
        hp(2, 2) += dx * idx + dy * idy;
        gp[0] -= iex;
        gp[1] -= iey;
        gp[2] -= dx * iex + dy * iey;
      }
    }
  }

  void evaluate_values(double const* const* parameters, double* residuals) const {
    const vec3<double> p0(parameters[0][0], parameters[0][1], parameters[0][2]);
    const vec3<double> v0(parameters[1][0], parameters[1][1], parameters[1][2]);
    const vec3<double> p1(parameters[2][0], parameters[2][1], parameters[2][2]);
    const vec3<double> v1(parameters[3][0], parameters[3][1], parameters[3][2]);
    const shared_terms<double> shared = shared_of(p0, p1, v1);
    for (const group& g : groups_) {
      const vec3<double> pose = pose_of(g.when, p0, v0, p1, v1, shared);
      const double c = std::cos(pose[2]), s = std::sin(pose[2]);
      for (std::size_t i = g.begin; i < g.end; ++i) {
        const point_match& m = matches_[i];
        const auto [rx, ry] = m.whiten(m.mx - (pose[0] + c * m.qx - s * m.qy),
                                       m.my - (pose[1] + s * m.qx + c * m.qy));
        residuals[2 * i] = m.sqrt_weight * rx;
        residuals[2 * i + 1] = m.sqrt_weight * ry;
      }
    }
  }

  std::vector<group> groups_;
  std::vector<point_match> matches_;
  bool isotropic_ = true;                ///< every match's L is the identity
  mutable std::vector<double> scratch_;  ///< residuals of squared_norm, reused
};

}  // namespace radar_extract::odometry
