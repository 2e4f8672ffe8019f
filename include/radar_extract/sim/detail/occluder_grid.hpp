// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace radar_extract::sim::detail {

/// An opaque primitive: a segment, or a disc when `radius > 0` (then `a` is the centre).
struct occluder {
  Eigen::Vector2d a{0.0, 0.0};
  Eigen::Vector2d b{0.0, 0.0};
  double radius = 0.0;
};

/// Distance along the unit ray o + t*d to the first hit of `s`, or +inf.
[[nodiscard]] inline double ray_hit(const occluder& s, const Eigen::Vector2d& o,
                                    const Eigen::Vector2d& d) noexcept {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (s.radius > 0.0) {
    const Eigen::Vector2d m = o - s.a;
    const double bq = m.dot(d);
    const double c = m.squaredNorm() - s.radius * s.radius;
    const double disc = bq * bq - c;
    if (disc < 0.0) return inf;
    const double t = -bq - std::sqrt(disc);
    return t >= 0.0 ? t : (c < 0.0 ? 0.0 : inf);
  }
  const Eigen::Vector2d e = s.b - s.a;
  const double den = d.x() * e.y() - d.y() * e.x();
  if (std::abs(den) < 1e-12) return inf;
  const Eigen::Vector2d w = s.a - o;
  const double t = (w.x() * e.y() - w.y() * e.x()) / den;
  const double u = (w.x() * d.y() - w.y() * d.x()) / den;
  return (t >= 0.0 && u >= 0.0 && u <= 1.0) ? t : inf;
}

/// @brief Uniform grid of occluders for ray casting (Amanatides-Woo traversal).
class occluder_grid {
 public:
  occluder_grid() = default;
  occluder_grid(std::vector<occluder> items, double cell_m)
      : items_(std::move(items)), cell_(cell_m) {
    if (items_.empty()) return;
    Eigen::Vector2d lo = items_[0].a, hi = items_[0].a;
    for (const auto& s : items_) {
      const double r = s.radius;
      const Eigen::Vector2d b = s.radius > 0.0 ? s.a : s.b;
      lo = lo.cwiseMin(s.a.cwiseMin(b) - Eigen::Vector2d::Constant(r));
      hi = hi.cwiseMax(s.a.cwiseMax(b) + Eigen::Vector2d::Constant(r));
    }
    origin_ = lo - Eigen::Vector2d::Constant(cell_);
    nx_ = static_cast<int>((hi.x() - origin_.x()) / cell_) + 2;
    ny_ = static_cast<int>((hi.y() - origin_.y()) / cell_) + 2;
    std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx_) *
                                                  static_cast<std::size_t>(ny_));
    for (std::size_t k = 0; k < items_.size(); ++k) {
      const auto& s = items_[k];
      const Eigen::Vector2d b = s.radius > 0.0 ? s.a : s.b;
      // Conservative: every cell of the (padded) bounding box the item's samples touch.
      const double len = (b - s.a).norm();
      const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.25 * cell_))));
      for (int i = 0; i <= steps; ++i) {
        const Eigen::Vector2d p = s.a + (b - s.a) * (static_cast<double>(i) / steps);
        const int r = s.radius > 0.0 ? 1 : 0;
        const int cx = cell_x(p.x()), cy = cell_y(p.y());
        for (int dx = -r; dx <= r; ++dx)
          for (int dy = -r; dy <= r; ++dy) {
            auto& c =
                cells[index(std::clamp(cx + dx, 0, nx_ - 1), std::clamp(cy + dy, 0, ny_ - 1))];
            if (c.empty() || c.back() != k) c.push_back(static_cast<std::uint32_t>(k));
          }
      }
    }
    start_.assign(cells.size() + 1, 0);
    for (std::size_t c = 0; c < cells.size(); ++c)
      start_[c + 1] = start_[c] + static_cast<std::uint32_t>(cells[c].size());
    ids_.reserve(start_.back());
    for (const auto& c : cells) ids_.insert(ids_.end(), c.begin(), c.end());
  }

  [[nodiscard]] bool empty() const noexcept { return items_.empty(); }

  /// Distance to the first occluder along the unit ray from `o` in direction `d`, at most
  /// `max_t` (returned when nothing is hit).
  [[nodiscard]] double cast(const Eigen::Vector2d& o, const Eigen::Vector2d& d,
                            double max_t) const noexcept {
    if (items_.empty()) return max_t;
    double best = max_t;
    // Clip the ray to the grid box.
    const Eigen::Vector2d lo = origin_;
    const Eigen::Vector2d hi = origin_ + Eigen::Vector2d(nx_ * cell_, ny_ * cell_);
    double t0 = 0.0, t1 = max_t;
    for (int ax = 0; ax < 2; ++ax) {
      if (std::abs(d[ax]) < 1e-15) {
        if (o[ax] < lo[ax] || o[ax] > hi[ax]) return max_t;
        continue;
      }
      double ta = (lo[ax] - o[ax]) / d[ax], tb = (hi[ax] - o[ax]) / d[ax];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 > t1) return max_t;
    const Eigen::Vector2d p = o + (t0 + 1e-9) * d;
    int cx = std::clamp(cell_x(p.x()), 0, nx_ - 1), cy = std::clamp(cell_y(p.y()), 0, ny_ - 1);
    const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    const double dtx = std::abs(d.x()) > 1e-15 ? cell_ / std::abs(d.x()) : inf;
    const double dty = std::abs(d.y()) > 1e-15 ? cell_ / std::abs(d.y()) : inf;
    const double bx = origin_.x() + (cx + (sx > 0 ? 1 : 0)) * cell_;
    const double by = origin_.y() + (cy + (sy > 0 ? 1 : 0)) * cell_;
    double tx = std::abs(d.x()) > 1e-15 ? (bx - o.x()) / d.x() : inf;
    double ty = std::abs(d.y()) > 1e-15 ? (by - o.y()) / d.y() : inf;
    while (true) {
      const std::size_t c = index(cx, cy);
      for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k)
        best = std::min(best, ray_hit(items_[ids_[k]], o, d));
      const double exit = std::min(tx, ty);
      if (best <= exit || exit > t1) break;
      if (tx < ty) {
        cx += sx;
        tx += dtx;
        if (cx < 0 || cx >= nx_) break;
      } else {
        cy += sy;
        ty += dty;
        if (cy < 0 || cy >= ny_) break;
      }
    }
    return best;
  }

 private:
  [[nodiscard]] int cell_x(double x) const noexcept {
    return static_cast<int>(std::floor((x - origin_.x()) / cell_));
  }
  [[nodiscard]] int cell_y(double y) const noexcept {
    return static_cast<int>(std::floor((y - origin_.y()) / cell_));
  }
  [[nodiscard]] std::size_t index(int cx, int cy) const noexcept {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(cx);
  }

  std::vector<occluder> items_;
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> ids_;
  Eigen::Vector2d origin_{0.0, 0.0};
  double cell_ = 4.0;
  int nx_ = 0, ny_ = 0;
};

}  // namespace radar_extract::sim::detail
