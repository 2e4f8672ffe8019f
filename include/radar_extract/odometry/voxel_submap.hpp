// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <radar_extract/error.hpp>

namespace radar_extract::odometry {

/// What a kept map point is once later points of the same voxel (within the minimum spacing of
/// it) refresh it. `first`: the first point stays (vtr3); `centroid`: the mean of every point
/// merged into it since it was created; `window_centroid`: the mean of the points merged into
/// it during the last `lifetime` scans; `closest_to_centre`: of those merged points, the one
/// nearest the voxel centre; `first_scan_centroid`: the mean of the points merged during the
/// scan that created it, then fixed like `first`. All keep one representative per merge, so
/// the map density is the same; `first` and `first_scan_centroid` depend on the age of the
/// inserts, the others do not.
enum class map_point_rule {
  first,
  centroid,
  window_centroid,
  closest_to_centre,
  first_scan_centroid
};

/// The nearest sub-map point of a query and its squared distance.
struct neighbor {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double distance_sq = 0.0;
};

/// @brief The sub-map: a 2D voxel hash holding up to `max_points_per_voxel` points per voxel
/// (1 by default: the first point kept, as in vtr3; more, at least `min_spacing_m` apart, as
/// in CT-ICP / KISS-ICP), with point life times counted in scans, so it holds about the last
/// `lifetime` scans. Nearest-neighbour search walks rings of voxels outward and stops as soon
/// as no farther ring can hold a closer point, so it is exact within the gate.
class voxel_submap {
 public:
  static constexpr double min_voxel_m = 0.01;   ///< smallest voxel edge accepted
  static constexpr double max_voxel_m = 100.0;  ///< largest voxel edge accepted
  /// @param voxel_size_m voxel edge (> 0), 1 m by default
  /// @param lifetime_scans scans a point survives without being refreshed (>= 1), 3 by default
  /// @param max_points_per_voxel points kept per voxel (>= 1)
  /// @param min_spacing_m a new point nearer than this to a kept one only refreshes it (>= 0)
  /// @param rule what a refreshed point becomes (`map_point_rule`)
  explicit voxel_submap(double voxel_size_m = 1.0, int lifetime_scans = 3,
                        std::size_t max_points_per_voxel = 1, double min_spacing_m = 0.0,
                        map_point_rule rule = map_point_rule::first)
      : voxel_(voxel_size_m),
        inv_voxel_(1.0 / voxel_size_m),
        lifetime_(lifetime_scans),
        max_points_(max_points_per_voxel),
        min_spacing_sq_(min_spacing_m * min_spacing_m),
        rule_(rule) {
    if (!(voxel_size_m >= min_voxel_m) || !(voxel_size_m <= max_voxel_m))
      throw input_error("voxel_submap: voxel_size_m",
                        std::to_string(voxel_size_m) + " is outside the allowed range [0.01, 100]");
    if (lifetime_scans < 1) throw input_error("voxel_submap: lifetime_scans", "must be >= 1");
    if (max_points_per_voxel < 1)
      throw input_error("voxel_submap: max_points_per_voxel", "must be >= 1");
    if (!(min_spacing_m >= 0.0) || !std::isfinite(min_spacing_m))
      throw input_error("voxel_submap: min_spacing_m", "must be >= 0 and finite");
  }

  /// Adds world-frame points. A point is kept if its voxel has room and no kept point lies
  /// within the minimum spacing; otherwise it is merged into the nearest kept point of the
  /// voxel (by the `map_point_rule`), which gets a full life time (so with one point per
  /// voxel, a voxel hit again lives on).
  void insert(const std::vector<Eigen::Vector2d>& points) {
    for (const auto& p : points) {
      if (!p.allFinite()) continue;
      const std::uint64_t key = key_of(p);
      auto& pts = cells_[key].points;
      entry* nearest_kept = nullptr;
      double best = std::numeric_limits<double>::infinity();
      for (auto& e : pts) {
        const double d = (e.point - p).squaredNorm();
        if (d < best) {
          best = d;
          nearest_kept = &e;
        }
      }
      if (nearest_kept == nullptr || (pts.size() < max_points_ && best >= min_spacing_sq_)) {
        entry e{p, lifetime_, p, 1.0, scan_, {}};
        if (rule_ == map_point_rule::window_centroid) {
          e.slots.assign(static_cast<std::size_t>(lifetime_), Eigen::Vector3d::Zero());
          e.slots[slot()] = Eigen::Vector3d(p.x(), p.y(), 1.0);
        }
        pts.push_back(std::move(e));
        ++count_;
      } else {
        merge(*nearest_kept, p, key);
      }
    }
  }

  /// Ends a scan: every point loses one life; points at zero and empty voxels are removed.
  void age() {
    ++scan_;
    for (auto it = cells_.begin(); it != cells_.end();) {
      auto& pts = it->second.points;
      for (std::size_t i = 0; i < pts.size();) {
        if (--pts[i].life <= 0) {
          pts[i] = std::move(pts.back());
          pts.pop_back();
          --count_;
        } else {
          if (rule_ == map_point_rule::window_centroid) drop_oldest(pts[i]);
          ++i;
        }
      }
      if (pts.empty())
        it = cells_.erase(it);
      else
        ++it;
    }
  }

  /// The key of the voxel holding `p` (equal keys: the same voxel).
  [[nodiscard]] std::uint64_t voxel_key(const Eigen::Vector2d& p) const noexcept {
    return key_of(p);
  }

  /// The nearest point within `gate_m` of `q`, if any (exact).
  [[nodiscard]] std::optional<neighbor> nearest(const Eigen::Vector2d& q, double gate_m) const {
    if (cells_.empty() || !q.allFinite()) return std::nullopt;
    const std::int64_t cx = index_of(q.x()), cy = index_of(q.y());
    const double gate_sq = gate_m * gate_m;
    double best = gate_sq;
    const Eigen::Vector2d* best_p = nullptr;
    const auto rings = static_cast<std::int64_t>(std::ceil(gate_m * inv_voxel_)) + 1;
    auto visit = [&](std::int64_t ix, std::int64_t iy) {
      const auto it = cells_.find(pack(ix, iy));
      if (it == cells_.end()) return;
      for (const auto& e : it->second.points) {
        const double d = (e.point - q).squaredNorm();
        if (d <= best) {
          best = d;
          best_p = &e.point;
        }
      }
    };
    for (std::int64_t r = 0; r <= rings; ++r) {
      if (r == 0) {
        visit(cx, cy);
      } else {
        for (std::int64_t i = -r; i <= r; ++i) {
          visit(cx + i, cy - r);
          visit(cx + i, cy + r);
        }
        for (std::int64_t i = -r + 1; i <= r - 1; ++i) {
          visit(cx - r, cy + i);
          visit(cx + r, cy + i);
        }
      }
      // Every point in ring r+1 or beyond is at least r voxels away.
      const double bound = static_cast<double>(r) * voxel_;
      if (best_p != nullptr && best <= bound * bound) break;
      if (bound * bound > gate_sq) break;
    }
    if (best_p == nullptr) return std::nullopt;
    return neighbor{*best_p, best};
  }

  /// The unit normal of the local structure around `q` (PCA of the points in the 3x3 voxels
  /// around it) when it is line-like, else nothing; used to detect degenerate geometry.
  [[nodiscard]] std::optional<Eigen::Vector2d> local_normal(const Eigen::Vector2d& q) const {
    const std::int64_t cx = index_of(q.x()), cy = index_of(q.y());
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d outer = Eigen::Matrix2d::Zero();
    int n = 0;
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find(pack(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (const auto& e : it->second.points) {
          sum += e.point;
          outer += e.point * e.point.transpose();
          ++n;
        }
      }
    if (n < 3) return std::nullopt;
    const Eigen::Vector2d mean = sum / n;
    const Eigen::Matrix2d cov = outer / n - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    // Line-like: the spread across is well below the spread along.
    if (!(eig.eigenvalues()[0] < 0.1 * eig.eigenvalues()[1])) return std::nullopt;
    return Eigen::Vector2d(eig.eigenvectors().col(0));
  }

  /// Every point in the map (unordered).
  [[nodiscard]] std::vector<Eigen::Vector2d> points() const {
    std::vector<Eigen::Vector2d> out;
    out.reserve(count_);
    for (const auto& [k, c] : cells_)
      for (const auto& e : c.points) out.push_back(e.point);
    return out;
  }

  /// Number of points.
  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  /// Number of occupied voxels.
  [[nodiscard]] std::size_t voxel_count() const noexcept { return cells_.size(); }
  /// True if the map holds no point.
  [[nodiscard]] bool empty() const noexcept { return cells_.empty(); }
  /// Removes every point.
  void clear() noexcept {
    cells_.clear();
    count_ = 0;
  }
  /// The voxel edge in metres.
  [[nodiscard]] double voxel_size() const noexcept { return voxel_; }
  /// Life time of a point in scans.
  [[nodiscard]] int lifetime() const noexcept { return lifetime_; }
  /// Points kept per voxel at most.
  [[nodiscard]] std::size_t max_points_per_voxel() const noexcept { return max_points_; }
  /// What a refreshed point becomes.
  [[nodiscard]] map_point_rule rule() const noexcept { return rule_; }

 private:
  struct entry {
    Eigen::Vector2d point;
    int life;
    Eigen::Vector2d sum;  // centroid: every merged point
    double n;
    std::uint64_t born;                  // scan of creation
    std::vector<Eigen::Vector3d> slots;  // window_centroid: (sum x, sum y, count) per scan
  };

  // The ring slot of the current scan (window_centroid).
  [[nodiscard]] std::size_t slot() const noexcept {
    return static_cast<std::size_t>(scan_ % static_cast<std::uint64_t>(lifetime_));
  }

  void merge(entry& e, const Eigen::Vector2d& p, std::uint64_t key) {
    e.life = lifetime_;
    switch (rule_) {
      case map_point_rule::first:
        break;
      case map_point_rule::centroid:
        e.sum += p;
        e.n += 1.0;
        e.point = e.sum / e.n;
        break;
      case map_point_rule::first_scan_centroid:
        if (e.born == scan_) {
          e.sum += p;
          e.n += 1.0;
          e.point = e.sum / e.n;
        }
        break;
      case map_point_rule::window_centroid: {
        e.slots[slot()] += Eigen::Vector3d(p.x(), p.y(), 1.0);
        window_mean(e);
        break;
      }
      case map_point_rule::closest_to_centre: {
        const Eigen::Vector2d c = centre_of(key);
        if ((p - c).squaredNorm() < (e.point - c).squaredNorm()) e.point = p;
        break;
      }
    }
  }

  // Ends a scan for one point: the slot about to be reused holds the scan that left the window.
  void drop_oldest(entry& e) const {
    e.slots[slot()].setZero();
    window_mean(e);
  }

  static void window_mean(entry& e) {
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    for (const auto& s : e.slots) t += s;
    if (t.z() > 0.0) e.point = t.head<2>() / t.z();
  }

  [[nodiscard]] Eigen::Vector2d centre_of(std::uint64_t key) const noexcept {
    const auto ix = static_cast<std::int32_t>(static_cast<std::uint32_t>(key >> 32U));
    const auto iy = static_cast<std::int32_t>(static_cast<std::uint32_t>(key & 0xffffffffULL));
    return {(static_cast<double>(ix) + 0.5) * voxel_, (static_cast<double>(iy) + 0.5) * voxel_};
  }
  struct cell {
    std::vector<entry> points;
  };
  struct key_hash {
    std::size_t operator()(std::uint64_t k) const noexcept {
      k ^= k >> 33U;  // splitmix-style finaliser: neighbouring voxels spread over buckets
      k *= 0xff51afd7ed558ccdULL;
      k ^= k >> 33U;
      return static_cast<std::size_t>(k);
    }
  };

  // floor, not truncation: the voxel at the origin must not be twice as wide. Clamped so
  // that a far (or huge) coordinate cannot overflow the conversion; keys wrap at 2^32 voxels.
  [[nodiscard]] std::int64_t index_of(double v) const noexcept {
    const double f = std::floor(v * inv_voxel_);
    constexpr double limit = 4.0e18;
    if (!(f > -limit)) return static_cast<std::int64_t>(-limit);
    if (!(f < limit)) return static_cast<std::int64_t>(limit);
    return static_cast<std::int64_t>(f);
  }
  [[nodiscard]] static std::uint64_t pack(std::int64_t ix, std::int64_t iy) noexcept {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32U) |
           static_cast<std::uint64_t>(static_cast<std::uint32_t>(iy));
  }
  [[nodiscard]] std::uint64_t key_of(const Eigen::Vector2d& p) const noexcept {
    return pack(index_of(p.x()), index_of(p.y()));
  }

  double voxel_;
  double inv_voxel_;
  int lifetime_;
  std::size_t max_points_;
  double min_spacing_sq_;
  map_point_rule rule_;
  std::uint64_t scan_ = 0;
  std::size_t count_ = 0;
  std::unordered_map<std::uint64_t, cell, key_hash> cells_;
};

}  // namespace radar_extract::odometry
