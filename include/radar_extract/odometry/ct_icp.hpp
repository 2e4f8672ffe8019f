// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Eigenvalues>
#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <radar_extract/error.hpp>
#include <radar_extract/odometry/gp_interpolation.hpp>
#include <radar_extract/odometry/knot_prior.hpp>
#include <radar_extract/odometry/normal_equations_cost.hpp>
#include <radar_extract/odometry/point_to_point_cost.hpp>
#include <radar_extract/odometry/pose_prior.hpp>
#include <radar_extract/odometry/scan_points_cost.hpp>
#include <radar_extract/odometry/scan_result.hpp>
#include <radar_extract/odometry/se2_lie.hpp>
#include <radar_extract/odometry/velocity_prior.hpp>
#include <radar_extract/odometry/voxel_submap.hpp>
#include <radar_extract/odometry/wnoa_prior.hpp>
#include <radar_extract/point_cloud.hpp>

namespace radar_extract::odometry {

/// A setting's value for messages: shortest text that reads back as the same double.
[[nodiscard]] inline std::string fmt_value(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

/// Robust loss on the point-to-point distance (applied as IRLS weights per point).
enum class robust_loss { l2, cauchy, huber };

/// In which order a scan's points enter the sub-map. With the `first` map point rule the first
/// point of a voxel stays, so the order decides which return represents the voxel. `azimuth`:
/// in azimuth (time) order, so a target smeared over several azimuths by the beam width is
/// kept at its earliest azimuth, a tangential bias that turns into a heading bias
/// (docs/odometry.md, "The Oxford heading bias"); `latest_azimuth`: the reverse (the latest
/// azimuth is kept; a diagnosis of that bias); `strongest`: strongest return first, i.e. the
/// beam's peak, with ties in azimuth order; `median_azimuth`: of a scan's returns in a voxel,
/// the middle one in azimuth order first, so the kept point is a measured return from the
/// middle of the smear, symmetric in azimuth.
enum class map_insert_order { azimuth, latest_azimuth, strongest, median_azimuth };

/// @brief Continuous-time point-to-point ICP against a sub-map of recent scans, with a WNOA
/// motion prior (paper Sec. III-A). One window per scan: knot k at the end of the previous
/// scan (pose locked, velocity free under a weak prior) and knot k1 at the latest point time
/// of this scan. Every point is placed with the pose interpolated at its azimuth's time.
class ct_icp {
 public:
  /// Every tunable; the defaults follow the reference pipelines (docs/odometry.md).
  struct settings {
    double voxel_size_m = 1.0;   ///< sub-map voxel edge
    int map_lifetime_scans = 3;  ///< scans a map point lives without being refreshed
    /// Points kept per voxel. 1 (vtr3): the first point only, so the point-to-point residual
    /// is quantised by the voxel; more (CT-ICP / KISS-ICP style) keeps the map dense.
    std::size_t max_points_per_voxel = 1;
    double min_point_spacing_m = 0.0;  ///< a new map point must be this far from kept ones
    /// What a refreshed map point becomes: the first point kept (vtr3), the centroid of the
    /// merged points, of those in the life window, or the one nearest the voxel centre.
    map_point_rule map_rule = map_point_rule::first;
    /// Which of a scan's returns in a voxel enters the map first (`map_insert_order`).
    map_insert_order insert_order = map_insert_order::azimuth;
    double max_pair_distance_m = 5.0;  ///< association gate
    robust_loss loss = robust_loss::cauchy;
    double loss_scale_m = 1.0;  ///< Cauchy / Huber k
    interpolation mode = interpolation::gp;
    bool motion_compensation = true;  ///< false: every point uses the pose at mid-scan
    double doppler_beta = 0.0;        ///< range += beta * (ray . v): 0 turns the correction off
    /// WNOA PSD (forward, lateral, yaw). Yaw 2e-3, not vtr3's 1e-2: turns were overshot and the
    /// heading wandered on straights (sim-F2 1 km: 0.82 % KITTI instead of 1.09 %,
    /// docs/odometry.md).
    std::array<double, 3> qc = {1.0, 1e-3, 2e-3};
    /// Prior on knot k's twist around the previous window's estimate (m/s, m/s, rad/s). Tight
    /// enough to carry the velocity from scan to scan (a loose one, 5 / 5 / 1, let the twist
    /// be re-guessed from each scan alone: 5.9 % KITTI drift on sim-F2 instead of 1.2 %).
    std::array<double, 3> velocity_prior_sigma = {0.3, 0.3, 0.05};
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
    double min_range_m = 2.0;     ///< points nearer are dropped
    double max_range_m = 200.0;   ///< points farther are dropped
    std::size_t min_points = 20;  ///< fewer usable points: prior only
    /// Fewer usable points than this fraction of the previous scan's: prior only (a sudden
    /// drop, e.g. a blocked sensor). Off (0) by default: with the tight twist prior the few
    /// points still help (sim-F2 1 km: 1.09 % KITTI off vs 1.24 % at 0.5).
    double min_points_ratio = 0.0;
    /// The drop-out check compares with the mean point count of this many recent scans (1:
    /// the previous scan). More scans keep a drop lasting a few scans (a vehicle passing close
    /// by, whose points would drag the estimate along) flagged, while a lasting change of
    /// scenery is accepted after about half as many scans.
    std::size_t points_reference_scans = 1;
    std::size_t min_matches = 15;    ///< fewer matches: prior only
    double min_matched_ratio = 0.2;  ///< matches / points below this: prior only
    int min_iterations = 2;          ///< ICP steps before convergence may be declared
    int max_iterations = 30;         ///< ICP step cap
    int solver_iterations = 3;       ///< Ceres iterations per ICP step
    double converge_translation_m = 0.01;
    double converge_rotation_rad = 0.1 * std::numbers::pi / 180.0;
    double max_velocity_change_mps = 5.0;  ///< per scan; larger jumps count as divergence
    double max_yaw_rate_change_rps = 1.5;  ///< per scan
    double degeneracy_ratio = 0.03;  ///< min/max eigenvalue of sum(n n^T) below this: degenerate
    /// true: a degenerate scan also takes its heading and yaw rate from the prediction (few,
    /// line-like points let the heading slip, and a wrong heading poisons the map).
    bool degenerate_hold_heading = true;
    /// After this many fallbacks in a row the velocity-jump gate is skipped once: its
    /// reference twist is then only a stale prediction, and gating against a wrong one locks
    /// the odometry in fallback for good. 0: always gate.
    int gate_reset_after = 2;
    bool bootstrap = true;  ///< re-solve the second scan after undistorting the first
    /// true: in those re-solves the end of the first scan (knot k) is free under
    /// `bootstrap_pose_sigma`, and the first scan's twist is read off where the second scan's
    /// first azimuths put it (else it is the solved twist at knot k, which averages both scans).
    bool bootstrap_free_start = false;
    std::array<double, 3> bootstrap_pose_sigma = {0.5, 0.5, 0.02};  ///< x, y [m], heading [rad]
    /// The second scan has no velocity to extrapolate: search translations within this radius
    /// (and headings within `initial_search_rad`) for the best overlap first; 0 turns it off.
    double initial_search_m = 8.0;
    double initial_search_rad = 0.1;  ///< heading half-range of that search
    /// A flagged scan (`too_few_points`, `too_few_matches`, `diverged`, `inconsistent`) is
    /// placed with the prediction; true keeps its points out of the sub-map and does not age
    /// the map, so a bad scan cannot corrupt what the next scans register against.
    bool keep_flagged_scans_out_of_map = true;
    /// After this many flagged scans in a row the map is rebuilt from the current scan placed
    /// with the prediction (the old map may have gone out of view); 0: never.
    int reseed_map_after = 4;
    /// The solved end pose may differ from the constant-velocity prediction by at most this
    /// much (m, deg) per scan; more is flagged `inconsistent` and the prediction is used.
    double max_prior_offset_m = 2.0;
    double max_prior_offset_deg = 20.0;
    /// At least this fraction of the matched points must end within `loss_scale_m` of their
    /// map point; fewer is flagged `inconsistent` (noise or a scan from elsewhere). 0: off.
    /// Real scans stay above 0.8 (Oxford K-strongest), noise and other places fall below.
    double min_inlier_ratio = 0.4;

    /// Upper bounds of the settings that drive quadratic or memory-heavy work (and the lower
    /// bound of the voxel, whose inverse scales every voxel index).
    static constexpr double min_voxel_size_m = 0.01, max_voxel_size_m = 100.0;
    /// The coarse search visits (2 r / half a voxel)^2 translations: at most 32 m and at most
    /// 32 voxels (8 m with 0.25 m voxels, ~5 s); 0.3 rad of heading (61 steps).
    static constexpr double max_initial_search_m = 32.0;
    static constexpr double max_initial_search_voxels = 32.0;
    static constexpr double max_initial_search_rad = 0.3;
    /// A nearest-neighbour query walks up to (2 gate / voxel)^2 voxels: at most 50 m and at
    /// most 100 voxels.
    static constexpr double max_pair_distance_limit_m = 50.0;
    static constexpr double max_pair_distance_voxels = 100.0;
    static constexpr int max_lifetime_scans = 1000;
    static constexpr std::size_t max_points_per_voxel_limit = 1000;
    static constexpr int max_iteration_limit = 1000;

    /// Throws input_error naming the first bad field, its value and the allowed range.
    void validate() const {
      auto bad = [](const char* field, const char* why) {
        throw input_error(std::string("ct_icp::settings.") + field, why);
      };
      auto range = [](const char* field, double v, double lo, double hi) {
        if (v >= lo && v <= hi) return;
        throw input_error(std::string("ct_icp::settings.") + field,
                          fmt_value(v) + " is outside the allowed range [" + fmt_value(lo) + ", " +
                              fmt_value(hi) + "]");
      };
      range("voxel_size_m", voxel_size_m, min_voxel_size_m, max_voxel_size_m);
      range("map_lifetime_scans", map_lifetime_scans, 1, max_lifetime_scans);
      range("max_points_per_voxel", static_cast<double>(max_points_per_voxel), 1,
            static_cast<double>(max_points_per_voxel_limit));
      range("min_point_spacing_m", min_point_spacing_m, 0.0, max_voxel_size_m);
      range("max_pair_distance_m", max_pair_distance_m, 1e-3, max_pair_distance_limit_m);
      range("initial_search_m", initial_search_m, 0.0,
            std::min(max_initial_search_m, max_initial_search_voxels * voxel_size_m));
      range("max_pair_distance_m", max_pair_distance_m, 1e-3,
            std::min(max_pair_distance_limit_m, max_pair_distance_voxels * voxel_size_m));
      range("initial_search_rad", initial_search_rad, 0.0, max_initial_search_rad);
      range("max_iterations", max_iterations, 1, max_iteration_limit);
      range("solver_iterations", solver_iterations, 1, max_iteration_limit);
      range("reseed_map_after", reseed_map_after, 0, max_iteration_limit);
      range("max_prior_offset_m", max_prior_offset_m, 1e-3, 1e3);
      range("max_prior_offset_deg", max_prior_offset_deg, 1e-3, 180.0);
      range("min_inlier_ratio", min_inlier_ratio, 0.0, 1.0);
      if (!(loss_scale_m > 0.0)) bad("loss_scale_m", "must be positive");
      if (!(marginal_scale > 0.0) || !std::isfinite(marginal_scale))
        bad("marginal_scale", "must be positive and finite");
      for (double s : previous_pose_sigma)
        if (!(s > 0.0) || !std::isfinite(s)) bad("previous_pose_sigma", "entries must be positive");
      if (!std::isfinite(doppler_beta)) bad("doppler_beta", "must be finite");
      for (double q : qc)
        if (!(q > 0.0) || !std::isfinite(q)) bad("qc", "entries must be positive");
      for (double s : velocity_prior_sigma)
        if (!(s > 0.0) || !std::isfinite(s))
          bad("velocity_prior_sigma", "entries must be positive");
      if (!(min_range_m >= 0.0) || !(max_range_m > min_range_m))
        bad("min_range_m/max_range_m", "need 0 <= min < max");
      if (!(min_points_ratio >= 0.0) || min_points_ratio >= 1.0)
        bad("min_points_ratio", "must be in [0, 1)");
      if (gate_reset_after < 0) bad("gate_reset_after", "must be >= 0");
      if (points_reference_scans < 1) bad("points_reference_scans", "must be >= 1");
      if (min_iterations < 1 || max_iterations < min_iterations)
        bad("min_iterations/max_iterations", "need 1 <= min <= max");
      if (!(converge_translation_m > 0.0) || !(converge_rotation_rad > 0.0))
        bad("converge_*", "thresholds must be positive");
      if (!(degeneracy_ratio >= 0.0) || degeneracy_ratio >= 1.0)
        bad("degeneracy_ratio", "must be in [0, 1)");
    }
  };

  /// A fresh odometry with default settings.
  ct_icp() : ct_icp(settings{}) {}
  /// A fresh odometry; throws input_error on bad settings.
  explicit ct_icp(const settings& s)
      : s_(checked(s)),
        map_(s.voxel_size_m, s.map_lifetime_scans, s.max_points_per_voxel, s.min_point_spacing_m,
             s.map_rule) {
    switch (s_.loss) {
      case robust_loss::cauchy:
        loss_ = std::make_unique<ceres::CauchyLoss>(s_.loss_scale_m);
        break;
      case robust_loss::huber:
        loss_ = std::make_unique<ceres::HuberLoss>(s_.loss_scale_m);
        break;
      case robust_loss::l2:
        break;
    }
  }

  /// The settings in use.
  [[nodiscard]] const settings& config() const noexcept { return s_; }
  /// The sub-map (world = the first scan's sensor frame at its timestamp).
  [[nodiscard]] const voxel_submap& submap() const noexcept { return map_; }

  /// Registers one scan's cloud (timestamp `cloud.scan_timestamp_us`) and returns the pose
  /// at that timestamp. Never throws for bad geometry: the result is flagged instead.
  /// Throws input_error if time goes backwards.
  [[nodiscard]] scan_result register_cloud(const point_cloud& cloud) {
    const auto start = clock::now();
    scan_result out;
    out.timestamp_us = cloud.scan_timestamp_us;
    prepared prep = prepare(cloud);
    out.points_used = prep.q.size();

    if (!prev_) {
      // First scan: the origin; the scan's motion is unknown, so it enters the map as is.
      const std::int64_t t_end = std::max(cloud.scan_timestamp_us, prep.t_max);
      prev_ = knot{t_end, vec3<double>::Zero(), vec3<double>::Zero()};
      first_ = prep;
      first_t_scan_ = cloud.scan_timestamp_us;
      remember_points(prep.q.size());
      const auto tm = clock::now();
      update_map(prep, *prev_, window{}, true);
      out.times.map_ms = ms_since(tm);
      out.status = scan_status::first_scan;
      out.converged = true;
      out.times.total_ms = ms_since(start);
      ++scans_;
      return out;
    }

    if (cloud.scan_timestamp_us < prev_->t_us - max_overlap_us)
      throw input_error("ct_icp::register_cloud: scan_timestamp_us",
                        "time went backwards (" + std::to_string(cloud.scan_timestamp_us) +
                            " after a scan ending at " + std::to_string(prev_->t_us) + ")");
    const std::int64_t t_end = std::max({cloud.scan_timestamp_us, prep.t_max, prev_->t_us + 1});
    window w;
    if (scans_ == 1 && s_.bootstrap) {
      // The first scan entered the map distorted by its unknown motion. Scan 2 is distorted
      // the same way, so first register it rigidly (every point at the window's end), read the
      // twist off that, re-anchor knot 0 (pose at the first timestamp = identity), rebuild
      // the map undistorted and solve again with motion compensation.
      const prepared rigid = collapse(prep, t_end);
      // Scans repeat their distortion one period apart, so the rigid motion spans a period.
      const std::int64_t period_us = cloud.scan_timestamp_us - first_t_scan_;
      const double period =
          1e-6 * static_cast<double>(period_us > 0 ? period_us : t_end - prev_->t_us);
      if (s_.initial_search_m > 0.0) {
        const auto ta = clock::now();
        prev_->vel = se2_log<double>(coarse_search(rigid, *prev_)) / period;
        out.times.search_ms += ms_since(ta);
      }
      w = solve_window(rigid, *prev_, t_end, out.times, start_prior{});
      // Time from the first stamp (pose = identity) to the end of the first scan.
      const double lead = 1e-6 * static_cast<double>(prev_->t_us - first_t_scan_);
      const bool free_start = s_.bootstrap_free_start && lead > 0.25 * period;
      start_prior boot;
      if (free_start) {
        boot.pose_free = true;
        boot.pose_sigma = s_.bootstrap_pose_sigma;
      }
      // Each pass re-places the first scan with the better twist; two or three suffice.
      vec3<double> twist = se2_log<double>(se2_between<double>(prev_->pose, w.pose1)) / period;
      for (int pass = 0; pass < 3 && !w.fallback; ++pass) {
        knot k0 = *prev_;
        k0.vel = twist;
        k0.pose = cv_extrapolate_pose<double>(vec3<double>::Zero(), k0.vel,
                                              1e-6 * static_cast<double>(k0.t_us - first_t_scan_));
        map_.clear();
        window placed;  // constant velocity through the first scan
        placed.t0 = placed.t1 = k0.t_us;
        placed.pose0 = placed.pose1 = k0.pose;
        placed.vel0 = placed.vel1 = k0.vel;
        update_map(first_, k0, placed, false);
        *prev_ = k0;
        w = solve_window(prep, *prev_, t_end, out.times, boot);
        const vec3<double> next =
            free_start && !w.fallback ? vec3<double>(se2_log<double>(w.pose0) / lead) : w.vel0;
        const bool settled = (next - twist).head<2>().norm() * period < s_.converge_translation_m &&
                             std::abs(next[2] - twist[2]) * period < s_.converge_rotation_rad;
        twist = next;
        if (settled) break;
      }
    } else {
      w = solve_window(prep, *prev_, t_end, out.times, next_start());
    }
    first_ = prepared{};
    // A flagged scan's state is partly the prediction: the next window starts as without
    // a marginal.
    marginal_.reset();
    if (w.marginal && w.status == scan_status::ok) marginal_ = w.marginal;

    // The pose and twist at the scan's own timestamp.
    const double dt = 1e-6 * static_cast<double>(t_end - prev_->t_us);
    const window_time at_scan = window_time::at(
        1e-6 * static_cast<double>(cloud.scan_timestamp_us - prev_->t_us), dt, s_.mode);
    const vec3<double> pose = at_scan.pose<double>(w.pose0, w.vel0, w.pose1, w.vel1);
    const vec3<double> vel = velocity_at(at_scan, w.pose0, w.vel0, w.pose1, w.vel1);
    out.pose = to_se2(pose);
    out.pose3 = out.pose.to_se3();
    out.velocity = vel;
    out.matches = w.matches;
    out.iterations = w.iterations;
    out.converged = w.converged;
    out.status = w.status;
    fallbacks_in_row_ = w.fallback ? fallbacks_in_row_ + 1 : 0;
    out.inlier_ratio = w.inlier_ratio;
    out.prior_offset_m = w.prior_offset_m;
    out.prior_offset_rad = w.prior_offset_rad;

    remember_points(prep.q.size());

    const auto tm = clock::now();
    if (!w.fallback || !s_.keep_flagged_scans_out_of_map) {
      update_map(prep, *prev_, w, true);
    } else if (s_.reseed_map_after > 0 && fallbacks_in_row_ >= s_.reseed_map_after) {
      // The old map has not matched for several scans: start again from this scan.
      map_.clear();
      update_map(prep, *prev_, w, false);
      out.status = out.status | scan_status::map_reseeded;
      fallbacks_in_row_ = 0;
    }
    out.times.map_ms = ms_since(tm);
    *prev_ = knot{t_end, w.pose1, w.vel1};
    ++scans_;
    out.times.total_ms = ms_since(start);
    return out;
  }

  /// Starts from a known state instead of the first scan: knot at `t_us` with `pose` and body
  /// twist `velocity`, and a sub-map of world-frame points (e.g. for tests or relocalisation).
  void start(std::int64_t t_us, const se2& pose, const Eigen::Vector3d& velocity,
             const std::vector<Eigen::Vector2d>& map_points) {
    reset();
    prev_ = knot{t_us, to_vec(pose), velocity};
    map_.insert(map_points);
    scans_ = 2;  // no bootstrap: the state is given
  }

  /// Forgets the trajectory and the sub-map.
  void reset() {
    prev_.reset();
    map_.clear();
    first_ = prepared{};
    marginal_.reset();
    scans_ = 0;
    fallbacks_in_row_ = 0;
    recent_points_.clear();
  }

 private:
  using clock = std::chrono::steady_clock;
  static constexpr std::int64_t max_overlap_us = 1'000'000;
  /// Row times farther than this from their scan's stamp are an input error.
  static constexpr std::int64_t max_point_offset_us = 10'000'000;
  /// Scan stamps beyond +-2^62 us (146 000 years) are an input error: differences stay exact.
  static constexpr std::int64_t max_timestamp_us = std::int64_t{1} << 62;
  static constexpr double locked_information = 1e12;  ///< a locked pose, as information

  struct knot {
    std::int64_t t_us = 0;
    vec3<double> pose = vec3<double>::Zero();
    vec3<double> vel = vec3<double>::Zero();
  };
  /// A solved window [t0, t1].
  struct window {
    std::int64_t t0 = 0, t1 = 0;
    vec3<double> pose0 = vec3<double>::Zero(), vel0 = vec3<double>::Zero();
    vec3<double> pose1 = vec3<double>::Zero(), vel1 = vec3<double>::Zero();
    std::size_t matches = 0;
    int iterations = 0;
    bool converged = false;
    bool fallback = false;
    double inlier_ratio = 0.0;
    double prior_offset_m = 0.0, prior_offset_rad = 0.0;
    scan_status status = scan_status::ok;
    std::optional<knot_matrix> marginal;  ///< information of knot k1 (marginalize_previous)
  };
  /// How knot k enters a window: locked, free under a diagonal pose prior, or free under a
  /// joint pose-and-twist prior (square-root information).
  struct start_prior {
    bool pose_free = false;
    std::array<double, 3> pose_sigma{};
    std::optional<knot_matrix> sqrt_info;
  };
  /// Range-filtered points grouped by azimuth time.
  struct prepared {
    std::vector<Eigen::Vector2d> q;        ///< sensor-frame points
    std::vector<Eigen::Vector2d> ray;      ///< unit rays (Doppler)
    std::vector<float> intensity;          ///< per point (map insertion order)
    std::vector<std::int64_t> group_t;     ///< per group: time
    std::vector<std::size_t> group_begin;  ///< per group: first point; size groups+1
    std::int64_t t_max = 0;
  };

  static const settings& checked(const settings& s) {
    s.validate();
    return s;
  }

  static double ms_since(clock::time_point t) {
    return std::chrono::duration<double, std::milli>(clock::now() - t).count();
  }

  [[nodiscard]] prepared prepare(const point_cloud& cloud) const {
    std::vector<const radar_point*> pts;
    pts.reserve(cloud.size());
    for (const auto& p : cloud) {
      const double r = std::hypot(p.x_m, p.y_m);
      if (!std::isfinite(r) || r < s_.min_range_m || r > s_.max_range_m || r <= 0.0) continue;
      pts.push_back(&p);
    }
    const std::int64_t t_scan = cloud.scan_timestamp_us;
    // A point's azimuth time must lie near its scan's stamp; checked before any arithmetic on
    // it (a row stamp of INT64_MAX would overflow) and before the state changes.
    if (t_scan < -max_timestamp_us || t_scan > max_timestamp_us)
      throw input_error("ct_icp::register_cloud: scan_timestamp_us",
                        std::to_string(t_scan) + " is outside the allowed range [" +
                            std::to_string(-max_timestamp_us) + ", " +
                            std::to_string(max_timestamp_us) + "] us");
    for (const radar_point* p : pts)
      if (p->timestamp_us < t_scan - max_point_offset_us ||
          p->timestamp_us > t_scan + max_point_offset_us)
        throw input_error("ct_icp::register_cloud: point timestamp_us",
                          "azimuth row " + std::to_string(p->azimuth_index) + " of the scan at " +
                              std::to_string(t_scan) + " us has time " +
                              std::to_string(p->timestamp_us) + " us, more than " +
                              std::to_string(max_point_offset_us / 1'000'000) +
                              " s from the scan's stamp");
    // Without motion compensation every point takes one time: the middle of the scan's
    // azimuth times, not the stamp (an Oxford stamp is the first azimuth, where knot k sits
    // locked, so a rigid scan placed there could not move the solution at all).
    std::int64_t t_rigid = t_scan;
    if (!s_.motion_compensation && !pts.empty()) {
      const auto [lo, hi] = std::minmax_element(pts.begin(), pts.end(),
                                                [](const radar_point* a, const radar_point* b) {
                                                  return a->timestamp_us < b->timestamp_us;
                                                });
      t_rigid = (*lo)->timestamp_us + ((*hi)->timestamp_us - (*lo)->timestamp_us) / 2;
    }
    auto time_of = [&](const radar_point* p) {
      return s_.motion_compensation ? p->timestamp_us : t_rigid;
    };
    std::stable_sort(pts.begin(), pts.end(), [&](const radar_point* a, const radar_point* b) {
      return time_of(a) < time_of(b);
    });
    prepared out;
    out.t_max = t_scan;
    out.q.reserve(pts.size());
    out.ray.reserve(pts.size());
    out.intensity.reserve(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector2d q(pts[i]->x_m, pts[i]->y_m);
      out.q.push_back(q);
      out.ray.push_back(q.normalized());
      out.intensity.push_back(pts[i]->intensity);
      const std::int64_t t = time_of(pts[i]);
      out.t_max = std::max(out.t_max, pts[i]->timestamp_us);
      if (out.group_t.empty() || out.group_t.back() != t) {
        out.group_t.push_back(t);
        out.group_begin.push_back(i);
      }
    }
    out.group_begin.push_back(pts.size());
    return out;
  }

  [[nodiscard]] static vec3<double> velocity_at(const window_time& w, const vec3<double>& pose0,
                                                const vec3<double>& vel0, const vec3<double>& pose1,
                                                const vec3<double>& vel1) {
    switch (w.how) {
      case window_time::kind::from_older:
        return vel0;
      case window_time::kind::from_newer:
        return vel1;
      case window_time::kind::gp:
        break;
    }
    return gp_interpolate_velocity<double>(pose0, vel0, pose1, vel1, w.weights);
  }

  /// The same points, all at one time (a rigid scan).
  [[nodiscard]] static prepared collapse(const prepared& p, std::int64_t t) {
    prepared out = p;
    out.group_t.assign(1, t);
    out.group_begin = {0, p.q.size()};
    return out;
  }

  /// A coarse rigid overlap search (subsampled points, translations within
  /// `initial_search_m`, headings within `initial_search_rad`) around knot k's pose; returns
  /// the best motion relative to it. Used once, when no velocity is known yet.
  [[nodiscard]] vec3<double> coarse_search(const prepared& prep, const knot& k0) const {
    if (prep.q.size() < s_.min_points || map_.empty()) return vec3<double>::Zero();
    const std::size_t stride = std::max<std::size_t>(1, prep.q.size() / 150);
    const double step = 0.5 * s_.voxel_size_m;
    const double near = 0.75 * s_.voxel_size_m;
    const int nt = static_cast<int>(std::ceil(s_.initial_search_m / step));
    const int nr = static_cast<int>(std::ceil(s_.initial_search_rad / 0.01));
    vec3<double> best = vec3<double>::Zero();
    long best_score = -1;
    for (int ir = -nr; ir <= nr; ++ir) {
      const double th = k0.pose[2] + 0.01 * ir;
      const double c = std::cos(th), s = std::sin(th);
      for (int ix = -nt; ix <= nt; ++ix)
        for (int iy = -nt; iy <= nt; ++iy) {
          const double dx = step * ix, dy = step * iy;
          if (dx * dx + dy * dy > s_.initial_search_m * s_.initial_search_m) continue;
          long score = 0;
          for (std::size_t i = 0; i < prep.q.size(); i += stride) {
            const Eigen::Vector2d w(k0.pose[0] + dx + c * prep.q[i].x() - s * prep.q[i].y(),
                                    k0.pose[1] + dy + s * prep.q[i].x() + c * prep.q[i].y());
            if (map_.nearest(w, near)) ++score;
          }
          // Ties go to the smaller motion.
          if (score > best_score ||
              (score == best_score && dx * dx + dy * dy < best.head<2>().squaredNorm())) {
            best_score = score;
            best = vec3<double>(dx, dy, 0.01 * ir);
          }
        }
    }
    const vec3<double> target(k0.pose[0] + best[0], k0.pose[1] + best[1], k0.pose[2] + best[2]);
    return se2_between<double>(k0.pose, target);
  }

  /// The sensor-frame point after the Doppler range correction.
  [[nodiscard]] Eigen::Vector2d corrected(const prepared& p, std::size_t i,
                                          const vec3<double>& vel) const {
    if (s_.doppler_beta == 0.0) return p.q[i];
    const double radial = p.ray[i].x() * vel[0] + p.ray[i].y() * vel[1];
    return p.q[i] + s_.doppler_beta * radial * p.ray[i];
  }

  [[nodiscard]] double weight_of(double d2) const {
    if (!loss_) return 1.0;
    double rho[3];
    loss_->Evaluate(d2, rho);
    return rho[1];
  }

  [[nodiscard]] bool jumped(const vec3<double>& vel, const vec3<double>& ref) const {
    return (vel.head<2>() - ref.head<2>()).norm() > s_.max_velocity_change_mps ||
           std::abs(vel[2] - ref[2]) > s_.max_yaw_rate_change_rps;
  }

  /// Remembers a scan's point count for the drop-out check.
  void remember_points(std::size_t n) {
    recent_points_.push_back(n);
    if (recent_points_.size() > s_.points_reference_scans)
      recent_points_.erase(recent_points_.begin());
  }
  /// The drop-out check's reference: the mean count of the remembered scans (0 if none).
  [[nodiscard]] double reference_points() const {
    if (recent_points_.empty()) return 0.0;
    double sum = 0.0;
    for (std::size_t c : recent_points_) sum += static_cast<double>(c);
    return sum / static_cast<double>(recent_points_.size());
  }

  /// Knot k's prior for a regular window.
  [[nodiscard]] start_prior next_start() const {
    start_prior sp;
    if (marginal_) {
      sp.sqrt_info = knot_prior::sqrt_information(s_.marginal_scale * *marginal_);
      if (sp.sqrt_info) return sp;
    }
    if (!s_.lock_previous_pose) {
      sp.pose_free = true;
      sp.pose_sigma = s_.previous_pose_sigma;
    }
    return sp;
  }

  window solve_window(const prepared& prep, const knot& k0, std::int64_t t1, stage_times& times,
                      const start_prior& start) {
    window w;
    w.t0 = k0.t_us;
    w.t1 = t1;
    const double dt = 1e-6 * static_cast<double>(t1 - k0.t_us);
    w.pose0 = k0.pose;
    w.vel0 = k0.vel;
    w.vel1 = k0.vel;
    w.pose1 = cv_extrapolate_pose<double>(k0.pose, k0.vel, dt);  // constant-velocity guess
    const vec3<double> pred_pose = w.pose1;
    auto fall_back = [&](scan_status why) {
      w.pose0 = k0.pose;
      w.pose1 = pred_pose;
      w.vel0 = k0.vel;
      w.vel1 = k0.vel;
      w.fallback = true;
      w.converged = false;
      w.status = w.status | why;
    };
    const std::size_t n = prep.q.size();
    if (n < s_.min_points || map_.empty() ||
        static_cast<double>(n) < s_.min_points_ratio * reference_points()) {
      fall_back(scan_status::too_few_points);
      return w;
    }
    const std::size_t groups = prep.group_t.size();
    std::vector<window_time> when(groups);
    for (std::size_t g = 0; g < groups; ++g)
      when[g] = window_time::at(1e-6 * static_cast<double>(prep.group_t[g] - k0.t_us), dt, s_.mode);

    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = s_.solver_iterations;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    options.num_threads = 1;
    const double gate = s_.max_pair_distance_m;
    const double inlier_sq = s_.loss_scale_m * s_.loss_scale_m;
    std::vector<point_match> matches;
    std::vector<Eigen::Vector2d> matched_map;
    for (int it = 1; it <= s_.max_iterations; ++it) {
      // Association: undistort every point with the current trajectory and find its neighbour.
      auto ta = clock::now();
      std::size_t count = 0, inliers = 0;
      matched_map.clear();
      auto cost = std::make_unique<scan_points_cost>();
      for (std::size_t g = 0; g < groups; ++g) {
        matches.clear();
        const vec3<double> pose = when[g].pose<double>(w.pose0, w.vel0, w.pose1, w.vel1);
        const vec3<double> vel = s_.doppler_beta == 0.0
                                     ? vec3<double>::Zero()
                                     : velocity_at(when[g], w.pose0, w.vel0, w.pose1, w.vel1);
        const double c = std::cos(pose[2]), s = std::sin(pose[2]);
        for (std::size_t i = prep.group_begin[g]; i < prep.group_begin[g + 1]; ++i) {
          const Eigen::Vector2d q = corrected(prep, i, vel);
          const Eigen::Vector2d world(pose[0] + c * q.x() - s * q.y(),
                                      pose[1] + s * q.x() + c * q.y());
          const auto nb = map_.nearest(world, gate);
          if (!nb) continue;
          matches.push_back(
              {q.x(), q.y(), nb->point.x(), nb->point.y(), std::sqrt(weight_of(nb->distance_sq))});
          matched_map.push_back(nb->point);
          ++count;
          if (nb->distance_sq < inlier_sq) ++inliers;
        }
        cost->add_azimuth(when[g], matches);
      }
      times.association_ms += ms_since(ta);
      w.matches = count;
      w.inlier_ratio = count > 0 ? static_cast<double>(inliers) / static_cast<double>(count) : 0.0;
      w.iterations = it;
      if (count < s_.min_matches ||
          static_cast<double>(count) < s_.min_matched_ratio * static_cast<double>(n)) {
        fall_back(scan_status::too_few_matches);
        return w;
      }

      // Solve: WNOA prior + weak prior on knot k's twist + one cost per matched azimuth.
      auto ts = clock::now();
      double p0[3] = {w.pose0[0], w.pose0[1], w.pose0[2]};
      double v0[3] = {w.vel0[0], w.vel0[1], w.vel0[2]};
      double p1[3] = {w.pose1[0], w.pose1[1], w.pose1[2]};
      double v1[3] = {w.vel1[0], w.vel1[1], w.vel1[2]};
      {
        ceres::Problem problem;
        problem.AddResidualBlock(wnoa_prior::make_cost(dt, s_.qc), nullptr, p0, v0, p1, v1);
        const bool p0_locked = !start.sqrt_info && !start.pose_free;
        if (start.sqrt_info)
          problem.AddResidualBlock(knot_prior::make_cost(k0.pose, k0.vel, *start.sqrt_info),
                                   nullptr, p0, v0);
        else if (start.pose_free)
          problem.AddResidualBlock(pose_prior::make_cost(k0.pose, start.pose_sigma), nullptr, p0);
        else
          problem.SetParameterBlockConstant(p0);
        problem.AddResidualBlock(
            velocity_prior::make_cost({k0.vel[0], k0.vel[1], k0.vel[2]}, s_.velocity_prior_sigma),
            nullptr, v0);
        problem.AddResidualBlock(new normal_equations_cost<scan_points_cost>(std::move(cost)),
                                 nullptr, p0, v0, p1, v1);
        ceres::Solver::Summary summary;
        ceres::Solve(options, &problem, &summary);
        times.solve_ms += ms_since(ts);
        const vec3<double> np0(p0[0], p0[1], p0[2]);
        const vec3<double> np1(p1[0], p1[1], p1[2]), nv0(v0[0], v0[1], v0[2]),
            nv1(v1[0], v1[1], v1[2]);
        if (!summary.IsSolutionUsable() || !np0.allFinite() || !np1.allFinite() ||
            !nv0.allFinite() || !nv1.allFinite()) {
          fall_back(scan_status::diverged);
          return w;
        }
        const vec3<double> step = se2_between<double>(w.pose1, np1);
        w.pose0 = np0;
        w.pose1 = np1;
        w.vel0 = nv0;
        w.vel1 = nv1;
        const bool done = it >= s_.min_iterations &&
                          step.head<2>().norm() < s_.converge_translation_m &&
                          std::abs(wrap(step[2])) < s_.converge_rotation_rad;
        if (s_.marginalize_previous && (done || it == s_.max_iterations)) {
          const auto tm = clock::now();
          w.marginal = marginalize(problem, p0, v0, p1, v1, p0_locked);
          times.solve_ms += ms_since(tm);
        }
        if (done) {
          w.converged = true;
          break;
        }
      }
    }
    if ((s_.gate_reset_after == 0 || fallbacks_in_row_ < s_.gate_reset_after) &&
        (jumped(w.vel1, k0.vel) || jumped(w.vel0, k0.vel))) {
      fall_back(scan_status::diverged);
      return w;
    }
    // Against the motion prior: how far the solution moved the predicted end pose, and how
    // many points it explains. Not during the bootstrap (no velocity to predict with yet).
    const vec3<double> off = se2_between<double>(pred_pose, w.pose1);
    w.prior_offset_m = off.head<2>().norm();
    w.prior_offset_rad = std::abs(wrap(off[2]));
    if (scans_ >= 2 && (w.prior_offset_m > s_.max_prior_offset_m ||
                        w.prior_offset_rad > s_.max_prior_offset_deg * std::numbers::pi / 180.0 ||
                        w.inlier_ratio < s_.min_inlier_ratio)) {
      fall_back(scan_status::inconsistent);
      return w;
    }
    if (!w.converged) w.status = w.status | scan_status::not_converged;
    check_degeneracy(matched_map, pred_pose, k0.vel, w);
    return w;
  }

  /// The information of knot k1 = (p1, v1) with knot k = (p0, v0) marginalised out, from the
  /// Gauss-Newton Hessian J^T J of `problem` at its current values (IRLS weights included).
  /// A locked p0 counts as known.
  [[nodiscard]] static std::optional<knot_matrix> marginalize(ceres::Problem& problem, double* p0,
                                                              double* v0, double* p1, double* v1,
                                                              bool p0_locked) {
    if (p0_locked) problem.SetParameterBlockVariable(p0);
    ceres::Problem::EvaluateOptions eo;
    eo.parameter_blocks = {p0, v0, p1, v1};
    ceres::CRSMatrix jac;
    const bool ok = problem.Evaluate(eo, nullptr, nullptr, nullptr, &jac);
    if (p0_locked) problem.SetParameterBlockConstant(p0);
    if (!ok || jac.num_cols != 12) return std::nullopt;
    Eigen::Matrix<double, 12, 12> h = Eigen::Matrix<double, 12, 12>::Zero();
    Eigen::Matrix<double, 12, 1> row;
    for (std::size_t r = 0; r + 1 < jac.rows.size(); ++r) {
      row.setZero();
      for (auto k = static_cast<std::size_t>(jac.rows[r]);
           k < static_cast<std::size_t>(jac.rows[r + 1]); ++k)
        row[jac.cols[k]] = jac.values[k];
      h.noalias() += row * row.transpose();
    }
    if (p0_locked) h.topLeftCorner<3, 3>().diagonal().array() += locked_information;
    return knot_prior::marginal_information(h);
  }

  /// Point-to-point ICP slides along a corridor; the structure's normals show it. The
  /// unobserved direction is taken from the motion prior instead.
  void check_degeneracy(const std::vector<Eigen::Vector2d>& matched_map,
                        const vec3<double>& pred_pose, const vec3<double>& pred_vel,
                        window& w) const {
    Eigen::Matrix2d info = Eigen::Matrix2d::Zero();
    std::size_t normals = 0, examined = 0;
    // A subsample is enough to see the structure.
    const std::size_t stride = std::max<std::size_t>(1, matched_map.size() / 400);
    for (std::size_t i = 0; i < matched_map.size(); i += stride) {
      ++examined;
      const auto nrm = map_.local_normal(matched_map[i]);
      if (!nrm) continue;
      info += *nrm * nrm->transpose();
      ++normals;
    }
    // Scattered points (no lines) constrain every direction; only line-dominated scenes count.
    if (normals < 10 || static_cast<double>(normals) < 0.5 * static_cast<double>(examined)) return;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(info);
    if (!(eig.eigenvalues()[0] < s_.degeneracy_ratio * eig.eigenvalues()[1])) return;
    const Eigen::Vector2d weak = eig.eigenvectors().col(0);
    const Eigen::Vector2d d = w.pose1.head<2>() - pred_pose.head<2>();
    w.pose1.head<2>() -= d.dot(weak) * weak;
    if (s_.degenerate_hold_heading) {
      w.pose1[2] = pred_pose[2];
      w.vel0[2] = pred_vel[2];
      w.vel1[2] = pred_vel[2];
    }
    // The same direction in the body frame for the twists.
    const double c = std::cos(w.pose1[2]), s = std::sin(w.pose1[2]);
    const Eigen::Vector2d weak_body(c * weak.x() + s * weak.y(), -s * weak.x() + c * weak.y());
    for (vec3<double>* v : {&w.vel0, &w.vel1}) {
      const Eigen::Vector2d dv = v->head<2>() - pred_vel.head<2>();
      v->head<2>() -= dv.dot(weak_body) * weak_body;
    }
    w.status = w.status | scan_status::degenerate;
  }

  /// Ages the map, then inserts the scan placed with the window's trajectory (so the map
  /// holds the last `map_lifetime_scans` scans). `as_is`: the first scan, unknown motion.
  void update_map(const prepared& prep, const knot& k0, const window& w, bool age_first) {
    if (age_first) map_.age();
    std::vector<Eigen::Vector2d> world;
    world.reserve(prep.q.size());
    const bool as_is = (w.t1 == 0 && w.t0 == 0);
    const double dt = as_is ? 1.0 : std::max(1e-9, 1e-6 * static_cast<double>(w.t1 - w.t0));
    for (std::size_t g = 0; g + 1 < prep.group_begin.size(); ++g) {
      vec3<double> pose = k0.pose, vel = vec3<double>::Zero();
      if (!as_is) {
        const window_time wt =
            window_time::at(1e-6 * static_cast<double>(prep.group_t[g] - w.t0), dt, s_.mode);
        pose = wt.pose<double>(w.pose0, w.vel0, w.pose1, w.vel1);
        if (s_.doppler_beta != 0.0) vel = velocity_at(wt, w.pose0, w.vel0, w.pose1, w.vel1);
      }
      const double c = std::cos(pose[2]), s = std::sin(pose[2]);
      for (std::size_t i = prep.group_begin[g]; i < prep.group_begin[g + 1]; ++i) {
        const Eigen::Vector2d q = corrected(prep, i, vel);
        world.emplace_back(pose[0] + c * q.x() - s * q.y(), pose[1] + s * q.x() + c * q.y());
      }
    }
    if (s_.insert_order == map_insert_order::strongest) {
      std::vector<std::size_t> order(world.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return prep.intensity[a] > prep.intensity[b];
      });
      std::vector<Eigen::Vector2d> sorted;
      sorted.reserve(world.size());
      for (std::size_t i : order) sorted.push_back(world[i]);
      world = std::move(sorted);
    } else if (s_.insert_order == map_insert_order::latest_azimuth) {
      std::reverse(world.begin(), world.end());
    } else if (s_.insert_order == map_insert_order::median_azimuth) {
      world = median_first_per_voxel(world);
    }
    map_.insert(world);
  }

  /// The same points, each voxel's middle point (in the given azimuth order) moved to the
  /// front, the others after them in their order; a voxel's first insert is its median.
  [[nodiscard]] std::vector<Eigen::Vector2d> median_first_per_voxel(
      const std::vector<Eigen::Vector2d>& world) const {
    std::vector<std::uint64_t> keys(world.size());
    std::unordered_map<std::uint64_t, std::size_t> count;
    count.reserve(world.size());
    for (std::size_t i = 0; i < world.size(); ++i) {
      keys[i] = map_.voxel_key(world[i]);
      ++count[keys[i]];
    }
    std::unordered_map<std::uint64_t, std::size_t> seen;
    seen.reserve(count.size());
    std::vector<Eigen::Vector2d> medians, rest;
    medians.reserve(count.size());
    rest.reserve(world.size());
    for (std::size_t i = 0; i < world.size(); ++i) {
      // The lower middle for an even count: (n - 1) / 2 points come before it.
      if (seen[keys[i]]++ == (count[keys[i]] - 1) / 2)
        medians.push_back(world[i]);
      else
        rest.push_back(world[i]);
    }
    medians.insert(medians.end(), rest.begin(), rest.end());
    return medians;
  }

  settings s_;
  voxel_submap map_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::optional<knot> prev_;
  std::optional<knot_matrix> marginal_;  ///< information of prev_ (marginalize_previous)
  prepared first_;
  std::int64_t first_t_scan_ = 0;
  std::size_t scans_ = 0;
  int fallbacks_in_row_ = 0;
  std::vector<std::size_t> recent_points_;  ///< point counts of the recent scans
};

}  // namespace radar_extract::odometry
