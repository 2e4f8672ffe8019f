// SPDX-License-Identifier: BSD-3-Clause
// The bodies of ct_icp's registration (ct_icp.hpp): the Ceres problem of each window, its
// cost functions, the coarse search, the map update and the marginalisation. Most of
// ct_icp.hpp's compile time is here (~20 s of g++ per translation unit), so a program with many
// units can compile them once: define RADAR_EXTRACT_SEPARATE_CT_ICP in all of them and include
// this header in exactly one (the project's own targets do, cmake/radar_extract_compiled.cmake).
// Without the macro ct_icp.hpp includes it and the library stays header-only.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <ceres/problem.h>
#include <ceres/solver.h>

#include <radar_extract/error.hpp>
#include <radar_extract/odometry/beam_covariance.hpp>
#include <radar_extract/odometry/ct_icp.hpp>
#include <radar_extract/odometry/ct_icp/coarse_search.hpp>
#include <radar_extract/odometry/ct_icp/degeneracy.hpp>
#include <radar_extract/odometry/ct_icp/map_update.hpp>
#include <radar_extract/odometry/ct_icp/marginalization.hpp>
#include <radar_extract/odometry/gp_interpolation.hpp>
#include <radar_extract/odometry/knot_prior.hpp>
#include <radar_extract/odometry/normal_equations_cost.hpp>
#include <radar_extract/odometry/point_to_point_cost.hpp>
#include <radar_extract/odometry/pose_prior.hpp>
#include <radar_extract/odometry/scan_points_cost.hpp>
#include <radar_extract/odometry/velocity_prior.hpp>
#include <radar_extract/odometry/wnoa_prior.hpp>

namespace radar_extract::odometry {

RADAR_EXTRACT_CT_ICP_INLINE scan_result ct_icp::register_cloud(const point_cloud& cloud) {
  const auto start = clock::now();
  scan_result out;
  out.timestamp_us = cloud.scan_timestamp_us;
  prepared prep = detail::prepare(cloud, s_.association);
  out.points_used = prep.q.size();

  if (!prev_) {
    // First scan: the origin; the scan's motion is unknown, so it enters the map as is.
    const std::int64_t t_end = end_knot_time(cloud, prep);
    prev_ = knot{t_end, vec3<double>::Zero(), vec3<double>::Zero()};
    first_ = prep;
    first_t_scan_ = cloud.scan_timestamp_us;
    remember_points(prep.q.size());
    const auto tm = clock::now();
    detail::update_map(map_, prep, *prev_, window{}, true, s_);
    out.times.map_ms = ms_since(tm);
    out.status = scan_status::first_scan;
    out.converged = true;
    out.times.total_ms = ms_since(start);
    ++scans_;
    prev_stamp_ = cloud.scan_timestamp_us;
    return out;
  }

  if (cloud.scan_timestamp_us < prev_->t_us - max_overlap_us)
    throw input_error("ct_icp::register_cloud: scan_timestamp_us",
                      "time went backwards (" + std::to_string(cloud.scan_timestamp_us) +
                          " after a scan ending at " + std::to_string(prev_->t_us) + ")");
  if (scans_ == 1 && s_.prior.end_knot_centres_stamp) {
    // The first scan's end knot, placed as end_knot_time now that its period is known (its
    // pose is the origin at zero velocity, so only the time moves).
    prev_->t_us =
        std::min(prev_->t_us, first_t_scan_ + (cloud.scan_timestamp_us - first_t_scan_) / 2);
  }
  const std::int64_t t_end = std::max(end_knot_time(cloud, prep), prev_->t_us + 1);
  window w;
  if (scans_ == 1 && s_.prior.bootstrap) {
    // The first scan entered the map distorted by its unknown motion. Scan 2 is distorted
    // the same way, so first register it rigidly (every point at the window's end), read the
    // twist off that, re-anchor knot 0 (pose at the first timestamp = identity), rebuild
    // the map undistorted and solve again with motion compensation.
    const prepared rigid = detail::collapse(prep, t_end);
    // Scans repeat their distortion one period apart, so the rigid motion spans a period.
    const std::int64_t period_us = cloud.scan_timestamp_us - first_t_scan_;
    const double period =
        1e-6 * static_cast<double>(period_us > 0 ? period_us : t_end - prev_->t_us);
    if (s_.association.initial_search_m > 0.0) {
      const auto ta = clock::now();
      prev_->vel = se2_log<double>(detail::coarse_search(rigid, *prev_, map_, s_.map.voxel_size_m,
                                                         s_.association, s_.fallback.min_points)) /
                   period;
      out.times.search_ms += ms_since(ta);
    }
    w = solve_window(rigid, *prev_, t_end, out.times, start_prior{});
    // Time from the first stamp (pose = identity) to the end of the first scan.
    const double lead = 1e-6 * static_cast<double>(prev_->t_us - first_t_scan_);
    const bool free_start = s_.prior.bootstrap_free_start && lead > 0.25 * period;
    start_prior boot;
    if (free_start) {
      boot.pose_free = true;
      boot.pose_sigma = s_.prior.bootstrap_pose_sigma;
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
      detail::update_map(map_, first_, k0, placed, false, s_);
      *prev_ = k0;
      w = solve_window(prep, *prev_, t_end, out.times, boot);
      const vec3<double> next =
          free_start && !w.fallback ? vec3<double>(se2_log<double>(w.pose0) / lead) : w.vel0;
      const bool settled =
          (next - twist).head<2>().norm() * period < s_.termination.converge_translation_m &&
          std::abs(next[2] - twist[2]) * period < s_.termination.converge_rotation_rad;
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
  const detail::segment_time at_scan = detail::locate(w, cloud.scan_timestamp_us, s_.prior.mode);
  const vec3<double> pose = detail::pose_at(w, at_scan);
  const vec3<double> vel = detail::velocity_at(w, at_scan);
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
  out.yaw_prior_strain = w.yaw_prior_strain;

  remember_points(prep.q.size());

  const auto tm = clock::now();
  if (!w.fallback || !s_.fallback.keep_flagged_scans_out_of_map) {
    detail::update_map(map_, prep, *prev_, w, true, s_);
  } else if (s_.fallback.reseed_map_after > 0 &&
             fallbacks_in_row_ >= s_.fallback.reseed_map_after) {
    // The old map has not matched for several scans: start again from this scan.
    map_.clear();
    detail::update_map(map_, prep, *prev_, w, false, s_);
    out.status = out.status | scan_status::map_reseeded;
    fallbacks_in_row_ = 0;
  }
  out.times.map_ms = ms_since(tm);
  *prev_ = knot{t_end, w.pose1, w.vel1};
  ++scans_;
  prev_stamp_ = cloud.scan_timestamp_us;
  out.times.total_ms = ms_since(start);
  return out;
}

RADAR_EXTRACT_CT_ICP_INLINE ct_icp::start_prior ct_icp::next_start() const {
  start_prior sp;
  if (marginal_) {
    sp.sqrt_info = knot_prior::sqrt_information(s_.prior.marginal_scale * *marginal_);
    if (sp.sqrt_info) return sp;
  }
  if (!s_.prior.lock_previous_pose) {
    sp.pose_free = true;
    sp.pose_sigma = s_.prior.previous_pose_sigma;
  }
  return sp;
}

RADAR_EXTRACT_CT_ICP_INLINE ct_icp::window ct_icp::solve_window(const prepared& prep,
                                                                const knot& k0, std::int64_t t1,
                                                                stage_times& times,
                                                                const start_prior& start) {
  // A sharp turn the tight yaw-rate prior holds back shows first as a solve that pulls knot k's
  // yaw rate several prior sigmas off the guess (docs/odometry.md, session 14): that scan is
  // solved again from the same guess with the prior loosened, and while the yaw rate keeps
  // changing by more than `strain_hold_sigmas` per scan the next scans are solved loosened too
  // (the turn's ramp). Not while bootstrapping (the coarse search's twist is no prediction).
  // Scans under the bound, outside a turn, take the single tight solve, as without it.
  const double bound = s_.fallback.strain_retry_sigmas;
  const double scale = s_.fallback.strain_retry_yaw_sigma_scale;
  const bool armed = bound > 0.0 && scale > 1.0 && scans_ >= 2;
  // The kept loosened solve; the scan reports the ordinary solve's strain (what triggered).
  auto loosened = [&](window&& kept, double first_strain) {
    yaw_prior_loosened_ = !(kept.yaw_prior_strain <= s_.fallback.strain_hold_sigmas);
    yaw_rate_step_ = kept.vel1[2] - k0.vel[2];
    kept.yaw_prior_strain = first_strain;
    kept.status = kept.status | scan_status::yaw_prior_loosened;
    return std::move(kept);
  };
  const bool hold = armed && yaw_prior_loosened_;
  yaw_prior_loosened_ = false;
  window w = solve_window_once(prep, k0, t1, times, start, 1.0, 0.0);
  if (hold) {
    // Inside the turn: also solve loosened from the yaw rate moved on by the last step, and
    // keep whichever explains more of the scan.
    window loose = solve_window_once(prep, k0, t1, times, start, scale, yaw_rate_step_);
    if (!loose.fallback && (w.fallback || loose.inlier_ratio >= w.inlier_ratio))
      return loosened(std::move(loose), w.yaw_prior_strain);
  }
  if (!armed || !(w.yaw_prior_strain > bound)) return w;
  window retry = solve_window_once(prep, k0, t1, times, start, scale, 0.0);
  if (retry.fallback) return w;
  return loosened(std::move(retry), w.yaw_prior_strain);
}

RADAR_EXTRACT_CT_ICP_INLINE ct_icp::window ct_icp::solve_window_once(
    const prepared& prep, const knot& k0, std::int64_t t1, stage_times& times,
    const start_prior& start, double yaw_sigma_scale, double guess_yaw_step) {
  window w;
  w.t0 = k0.t_us;
  w.t1 = t1;
  const double dt = 1e-6 * static_cast<double>(t1 - k0.t_us);
  w.pose0 = k0.pose;
  // The guess: constant velocity, the yaw rate moved by `guess_yaw_step` (0 but in a turn).
  vec3<double> guess = k0.vel;
  guess[2] += guess_yaw_step;
  w.vel0 = guess;
  w.vel1 = guess;
  w.pose1 = cv_extrapolate_pose<double>(k0.pose, guess, dt);
  const vec3<double> pred_pose = cv_extrapolate_pose<double>(k0.pose, k0.vel, dt);
  // Inner knots evenly spaced in time, started at constant velocity (none if the window is
  // too short to hold them 1 ms apart).
  const auto segments = static_cast<std::int64_t>(s_.prior.knots_per_scan);
  if (segments > 1 && t1 - k0.t_us >= 1000 * segments) {
    for (std::int64_t j = 1; j < segments; ++j) {
      const std::int64_t tj = k0.t_us + (t1 - k0.t_us) * j / segments;
      w.inner.push_back(knot{
          tj, cv_extrapolate_pose<double>(k0.pose, guess, 1e-6 * static_cast<double>(tj - k0.t_us)),
          guess});
    }
  }
  auto fall_back = [&](scan_status why) {
    w.pose0 = k0.pose;
    w.pose1 = pred_pose;
    w.vel0 = k0.vel;
    w.vel1 = k0.vel;
    w.inner.clear();  // two knots at one twist: constant velocity, as predicted
    w.fallback = true;
    w.converged = false;
    w.status = w.status | why;
  };
  const std::size_t n = prep.q.size();
  if (n < s_.fallback.min_points || map_.empty() ||
      static_cast<double>(n) < s_.fallback.min_points_ratio * reference_points()) {
    fall_back(scan_status::too_few_points);
    return w;
  }
  const std::size_t groups = prep.group_t.size();
  const std::size_t knots = w.inner.size() + 2;
  std::vector<detail::segment_time> when(groups);
  for (std::size_t g = 0; g < groups; ++g)
    when[g] = detail::locate(w, prep.group_t[g], s_.prior.mode);

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = s_.termination.solver_iterations;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.num_threads = 1;
  const double gate = s_.association.max_pair_distance_m;
  const beam_model beam =
      beam_model::of(s_.association.beam_width_deg, s_.association.beam_range_sigma_m,
                     s_.association.beam_floor_m, s_.association.beam_absolute);
  const double inlier_sq = s_.association.loss_scale_m * s_.association.loss_scale_m;
  std::vector<point_match> matches;
  std::vector<Eigen::Vector2d> matched_map;
  for (int it = 1; it <= s_.termination.max_iterations; ++it) {
    // Association: undistort every point with the current trajectory and find its neighbour.
    auto ta = clock::now();
    std::size_t count = 0, inliers = 0;
    matched_map.clear();
    // One cost per segment between two consecutive knots.
    std::vector<std::unique_ptr<scan_points_cost>> costs(knots - 1);
    for (auto& c : costs) c = std::make_unique<scan_points_cost>();
    for (std::size_t g = 0; g < groups; ++g) {
      matches.clear();
      const vec3<double> pose = detail::pose_at(w, when[g]);
      const vec3<double> vel = s_.association.doppler_beta == 0.0 ? vec3<double>::Zero()
                                                                  : detail::velocity_at(w, when[g]);
      const double c = std::cos(pose[2]), s = std::sin(pose[2]);
      for (std::size_t i = prep.group_begin[g]; i < prep.group_begin[g + 1]; ++i) {
        const Eigen::Vector2d q = detail::corrected(prep, i, vel, s_.association.doppler_beta);
        const Eigen::Vector2d world(pose[0] + c * q.x() - s * q.y(),
                                    pose[1] + s * q.x() + c * q.y());
        const auto nb = map_.nearest(world, gate);
        if (!nb) continue;
        matches.push_back(
            {q.x(), q.y(), nb->point.x(), nb->point.y(), std::sqrt(weight_of(nb->distance_sq))});
        if (s_.association.beam_covariance)
          beam_whitening(beam, {pose[0], pose[1]}, world, nb->point, matches.back());
        matched_map.push_back(nb->point);
        ++count;
        if (nb->distance_sq < inlier_sq) ++inliers;
      }
      costs[when[g].segment]->add_azimuth(when[g].when, matches);
    }
    times.association_ms += ms_since(ta);
    w.matches = count;
    w.inlier_ratio = count > 0 ? static_cast<double>(inliers) / static_cast<double>(count) : 0.0;
    w.iterations = it;
    if (count < s_.fallback.min_matches ||
        static_cast<double>(count) < s_.fallback.min_matched_ratio * static_cast<double>(n)) {
      fall_back(scan_status::too_few_matches);
      return w;
    }

    // Solve: WNOA priors between the knots + weak prior on knot k's twist + the points'
    // cost of each segment.
    auto ts = clock::now();
    std::vector<std::array<double, 3>> kp(knots), kv(knots);
    std::vector<std::int64_t> kt(knots);
    for (std::size_t j = 0; j < knots; ++j) {
      const knot kj = detail::knot_of(w, j);
      kt[j] = kj.t_us;
      kp[j] = {kj.pose[0], kj.pose[1], kj.pose[2]};
      kv[j] = {kj.vel[0], kj.vel[1], kj.vel[2]};
    }
    double* p0 = kp.front().data();
    double* v0 = kv.front().data();
    double* p1 = kp.back().data();
    double* v1 = kv.back().data();
    {
      ceres::Problem problem;
      for (std::size_t j = 0; j + 1 < knots; ++j)
        problem.AddResidualBlock(
            wnoa_prior::make_cost(knots == 2 ? dt : 1e-6 * static_cast<double>(kt[j + 1] - kt[j]),
                                  s_.prior.qc),
            nullptr, kp[j].data(), kv[j].data(), kp[j + 1].data(), kv[j + 1].data());
      const bool p0_locked = !start.sqrt_info && !start.pose_free;
      if (start.sqrt_info)
        problem.AddResidualBlock(knot_prior::make_cost(k0.pose, k0.vel, *start.sqrt_info), nullptr,
                                 p0, v0);
      else if (start.pose_free)
        problem.AddResidualBlock(pose_prior::make_cost(k0.pose, start.pose_sigma), nullptr, p0);
      else
        problem.SetParameterBlockConstant(p0);
      std::array<double, 3> vel_sigma = s_.prior.velocity_prior_sigma;
      vel_sigma[2] *= yaw_sigma_scale;
      problem.AddResidualBlock(
          velocity_prior::make_cost({k0.vel[0], k0.vel[1], k0.vel[2]}, vel_sigma), nullptr, v0);
      for (std::size_t j = 0; j + 1 < knots; ++j)
        if (costs[j]->size() > 0)
          problem.AddResidualBlock(new normal_equations_cost<scan_points_cost>(std::move(costs[j])),
                                   nullptr, kp[j].data(), kv[j].data(), kp[j + 1].data(),
                                   kv[j + 1].data());
      ceres::Solver::Summary summary;
      ceres::Solve(options, &problem, &summary);
      times.solve_ms += ms_since(ts);
      auto all_finite = [](const std::vector<std::array<double, 3>>& blocks) {
        return std::all_of(blocks.begin(), blocks.end(), [](const std::array<double, 3>& b) {
          return std::all_of(b.begin(), b.end(), [](double x) { return std::isfinite(x); });
        });
      };
      const bool finite = all_finite(kp) && all_finite(kv);
      if (!summary.IsSolutionUsable() || !finite) {
        fall_back(scan_status::diverged);
        return w;
      }
      const vec3<double> np1(p1[0], p1[1], p1[2]);
      const vec3<double> step = se2_between<double>(w.pose1, np1);
      w.pose0 = vec3<double>(p0[0], p0[1], p0[2]);
      w.pose1 = np1;
      w.vel0 = vec3<double>(v0[0], v0[1], v0[2]);
      w.vel1 = vec3<double>(v1[0], v1[1], v1[2]);
      for (std::size_t j = 1; j + 1 < knots; ++j) {
        w.inner[j - 1].pose = vec3<double>(kp[j][0], kp[j][1], kp[j][2]);
        w.inner[j - 1].vel = vec3<double>(kv[j][0], kv[j][1], kv[j][2]);
      }
      const bool done = it >= s_.termination.min_iterations &&
                        step.head<2>().norm() < s_.termination.converge_translation_m &&
                        std::abs(wrap(step[2])) < s_.termination.converge_rotation_rad;
      if (s_.prior.marginalize_previous && (done || it == s_.termination.max_iterations)) {
        const auto tm = clock::now();
        w.marginal = detail::marginalize(problem, p0, v0, p1, v1, p0_locked);
        times.solve_ms += ms_since(tm);
      }
      if (done) {
        w.converged = true;
        break;
      }
    }
  }
  w.yaw_prior_strain = std::abs(w.vel0[2] - k0.vel[2]) / s_.prior.velocity_prior_sigma[2];
  if ((s_.fallback.gate_reset_after == 0 || fallbacks_in_row_ < s_.fallback.gate_reset_after) &&
      (jumped(w.vel1, k0.vel) || jumped(w.vel0, k0.vel) ||
       std::any_of(w.inner.begin(), w.inner.end(),
                   [&](const knot& kj) { return jumped(kj.vel, k0.vel); }))) {
    fall_back(scan_status::diverged);
    return w;
  }
  // Against the motion prior: how far the solution moved the predicted end pose, and how
  // many points it explains. Not during the bootstrap (no velocity to predict with yet).
  const vec3<double> off = se2_between<double>(pred_pose, w.pose1);
  w.prior_offset_m = off.head<2>().norm();
  w.prior_offset_rad = std::abs(wrap(off[2]));
  if (scans_ >= 2 &&
      (w.prior_offset_m > s_.fallback.max_prior_offset_m ||
       w.prior_offset_rad > s_.fallback.max_prior_offset_deg * std::numbers::pi / 180.0 ||
       w.inlier_ratio < s_.fallback.min_inlier_ratio)) {
    fall_back(scan_status::inconsistent);
    return w;
  }
  if (!w.converged) w.status = w.status | scan_status::not_converged;
  detail::check_degeneracy(matched_map, pred_pose, k0.vel, map_, s_.fallback, w);
  return w;
}

}  // namespace radar_extract::odometry
