// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/se2.hpp>

namespace radar_extract::sim {

/// Body-frame velocity of the vehicle: forward speed (m/s) and yaw rate (rad/s).
struct body_velocity {
  double forward_mps = 0.0;
  double yaw_rate_rps = 0.0;
};

/// @brief A continuous ground-truth drive. It holds body velocities that are constant over
/// steps of `step_s` and integrates them exactly (straight lines and circular arcs), so the
/// pose is continuous at every time and its derivative is the body velocity of the step.
/// Time is in seconds since `start_us` (a Unix timestamp in microseconds).
class trajectory {
 public:
  trajectory() = default;
  /// @param start pose at time 0; @param controls one body velocity per step.
  trajectory(se2 start, std::int64_t start_us, double step_s, std::vector<body_velocity> controls)
      : controls_(std::move(controls)), start_us_(start_us), step_s_(step_s) {
    if (!(step_s > 0.0) || !std::isfinite(step_s))
      throw input_error("trajectory step_s", "must be a positive finite number of seconds");
    if (controls_.empty()) throw input_error("trajectory controls", "needs at least one step");
    knots_.reserve(controls_.size() + 1);
    knots_.push_back(start);
    for (std::size_t k = 0; k < controls_.size(); ++k) {
      const auto& c = controls_[k];
      if (!std::isfinite(c.forward_mps) || !std::isfinite(c.yaw_rate_rps))
        throw input_error("trajectory controls[" + std::to_string(k) + "]", "non-finite velocity");
      knots_.push_back(knots_.back() * increment(c, step_s));
    }
  }

  /// Relative motion over `dt` seconds at constant body velocity (exact SE(2) exponential).
  [[nodiscard]] static se2 increment(const body_velocity& v, double dt) noexcept {
    const double th = v.yaw_rate_rps * dt;
    const double d = v.forward_mps * dt;
    if (std::abs(th) < 1e-9) return {d * (1.0 - th * th / 6.0), d * th / 2.0, th};
    return {d * std::sin(th) / th, d * (1.0 - std::cos(th)) / th, th};
  }

  [[nodiscard]] double duration_s() const noexcept {
    return static_cast<double>(controls_.size()) * step_s_;
  }
  [[nodiscard]] std::int64_t start_us() const noexcept { return start_us_; }
  [[nodiscard]] std::int64_t end_us() const noexcept {
    return start_us_ + static_cast<std::int64_t>(std::floor(duration_s() * 1e6));
  }
  [[nodiscard]] double step_s() const noexcept { return step_s_; }
  [[nodiscard]] bool empty() const noexcept { return controls_.empty(); }
  [[nodiscard]] const std::vector<body_velocity>& controls() const noexcept { return controls_; }

  /// Seconds since the start of a Unix timestamp in microseconds.
  [[nodiscard]] double seconds_of(std::int64_t t_us) const noexcept {
    return static_cast<double>(t_us - start_us_) * 1e-6;
  }
  /// Pose `T_world_vehicle` at time t (seconds since start; clamped to the drive).
  [[nodiscard]] se2 pose_at(double t_s) const noexcept {
    const auto [k, tau] = locate(t_s);
    return knots_[k] * increment(controls_[std::min(k, controls_.size() - 1)], tau);
  }
  [[nodiscard]] se2 pose_at_us(std::int64_t t_us) const noexcept {
    return pose_at(seconds_of(t_us));
  }
  /// Body velocity at time t (seconds since start; clamped).
  [[nodiscard]] body_velocity velocity_at(double t_s) const noexcept {
    return controls_[std::min(locate(t_s).first, controls_.size() - 1)];
  }
  [[nodiscard]] body_velocity velocity_at_us(std::int64_t t_us) const noexcept {
    return velocity_at(seconds_of(t_us));
  }
  /// Distance driven from time 0 to the end.
  [[nodiscard]] double length_m() const noexcept {
    double s = 0.0;
    for (const auto& c : controls_) s += std::abs(c.forward_mps) * step_s_;
    return s;
  }

 private:
  [[nodiscard]] std::pair<std::size_t, double> locate(double t_s) const noexcept {
    const double t = std::clamp(t_s, 0.0, duration_s());
    auto k = static_cast<std::size_t>(t / step_s_);
    if (k >= controls_.size()) k = controls_.size() - 1;
    return {k, t - static_cast<double>(k) * step_s_};
  }

  std::vector<se2> knots_;
  std::vector<body_velocity> controls_;
  std::int64_t start_us_ = 0;
  double step_s_ = 0.01;
};

}  // namespace radar_extract::sim
