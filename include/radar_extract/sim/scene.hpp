// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <radar_extract/error.hpp>

/// Synthetic 2D worlds for the radar simulator. Coordinates are metres in a planar world
/// frame; sensor poses are radar_extract::se2 in the same frame (points map as
/// `world = pose * (r cos a, r sin a)`, the Boreas radar-frame convention).
namespace radar_extract::sim {

/// @brief A wall (building facade, fence): a line segment that reflects and occludes.
/// Reflectivity is in dB relative to the reference target; roughness jitters the scatterers
/// along the wall normal (metres, standard deviation).
struct wall {
  Eigen::Vector2d a{0.0, 0.0};  ///< first end point
  Eigen::Vector2d b{0.0, 0.0};  ///< second end point
  double reflectivity_db = 0.0;
  double roughness_m = 0.05;
  bool occludes = true;  ///< false for low features the beam passes over (kerbs, hedges)
};

/// @brief A box (car, kiosk): four walls. A moving box travels back and forth along
/// `travel` (centre goes from `centre` to `centre + travel` and back) at `speed_mps`.
struct box {
  Eigen::Vector2d centre{0.0, 0.0};
  double heading_rad = 0.0;  ///< direction of the length axis
  double length_m = 4.5;
  double width_m = 1.8;
  double reflectivity_db = 3.0;
  Eigen::Vector2d travel{0.0, 0.0};
  double speed_mps = 0.0;

  [[nodiscard]] bool moving() const noexcept { return speed_mps > 0.0 && travel.norm() > 0.0; }
  /// The centre at time t seconds (triangle wave along `travel`).
  [[nodiscard]] Eigen::Vector2d centre_at(double t_s) const noexcept {
    if (!moving()) return centre;
    const double len = travel.norm();
    const double s = std::fmod(std::abs(t_s * speed_mps), 2.0 * len);
    const double u = s <= len ? s / len : 2.0 - s / len;
    return centre + u * travel;
  }
  /// The velocity at time t seconds (the derivative of `centre_at`; zero when parked).
  [[nodiscard]] Eigen::Vector2d velocity_at(double t_s) const noexcept {
    if (!moving()) return Eigen::Vector2d::Zero();
    const double len = travel.norm();
    const double s = std::fmod(std::abs(t_s * speed_mps), 2.0 * len);
    const double sign = (s <= len) == (t_s >= 0.0) ? 1.0 : -1.0;
    return sign * speed_mps / len * travel;
  }
};

/// @brief A pole (lamp post, sign, tree trunk): a strong isotropic reflector that occludes.
struct pole {
  Eigen::Vector2d centre{0.0, 0.0};
  double radius_m = 0.15;
  double reflectivity_db = 6.0;
};

/// @brief A cluster of weak point scatterers (vegetation, clutter) inside a disc. It does
/// not occlude. `seed` fixes where its scatterers are.
struct scatter_cluster {
  Eigen::Vector2d centre{0.0, 0.0};
  double radius_m = 2.0;
  std::uint32_t count = 30;
  double reflectivity_db = -12.0;
  std::uint64_t seed = 0;
};

/// @brief A whole world. Users can fill it directly; `generate_urban_scene` builds one.
struct scene {
  std::vector<wall> walls;
  std::vector<box> boxes;
  std::vector<pole> poles;
  std::vector<scatter_cluster> clusters;

  /// Adds the four walls of an axis-free rectangle (corners in order) as walls.
  void add_polygon(const std::vector<Eigen::Vector2d>& corners, double reflectivity_db,
                   double roughness_m) {
    for (std::size_t i = 0; i < corners.size(); ++i)
      walls.push_back(
          {corners[i], corners[(i + 1) % corners.size()], reflectivity_db, roughness_m, true});
  }
  [[nodiscard]] bool empty() const noexcept {
    return walls.empty() && boxes.empty() && poles.empty() && clusters.empty();
  }
};

/// Checks a scene for values the simulator cannot use; throws input_error naming the item.
inline void validate(const scene& s) {
  const auto finite2 = [](const Eigen::Vector2d& v) {
    return std::isfinite(v.x()) && std::isfinite(v.y());
  };
  for (std::size_t i = 0; i < s.walls.size(); ++i) {
    const auto& w = s.walls[i];
    if (!finite2(w.a) || !finite2(w.b) || !std::isfinite(w.reflectivity_db) ||
        !(w.roughness_m >= 0.0))
      throw input_error("scene.walls[" + std::to_string(i) + "]", "non-finite or negative value");
  }
  for (std::size_t i = 0; i < s.boxes.size(); ++i) {
    const auto& b = s.boxes[i];
    if (!finite2(b.centre) || !finite2(b.travel) || !(b.length_m > 0.0) || !(b.width_m > 0.0) ||
        !std::isfinite(b.heading_rad) || !std::isfinite(b.reflectivity_db) || !(b.speed_mps >= 0.0))
      throw input_error("scene.boxes[" + std::to_string(i) + "]",
                        "needs finite centre/heading, positive size, non-negative speed");
  }
  for (std::size_t i = 0; i < s.poles.size(); ++i) {
    const auto& p = s.poles[i];
    if (!finite2(p.centre) || !(p.radius_m > 0.0) || !std::isfinite(p.reflectivity_db))
      throw input_error("scene.poles[" + std::to_string(i) + "]",
                        "needs finite centre, radius > 0");
  }
  for (std::size_t i = 0; i < s.clusters.size(); ++i) {
    const auto& c = s.clusters[i];
    if (!finite2(c.centre) || !(c.radius_m > 0.0) || !std::isfinite(c.reflectivity_db))
      throw input_error("scene.clusters[" + std::to_string(i) + "]",
                        "needs finite centre, radius > 0");
  }
}

}  // namespace radar_extract::sim
