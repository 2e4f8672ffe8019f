// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include <radar_extract/error.hpp>
#include <radar_extract/sim/random.hpp>
#include <radar_extract/sim/road_network.hpp>
#include <radar_extract/sim/scene.hpp>

namespace radar_extract::sim {

/// Knobs of the procedural city. Defaults give a dense European-style centre.
struct urban_parameters {
  std::size_t blocks_x = 6;  ///< blocks along x (streets = blocks + 1)
  std::size_t blocks_y = 6;
  double block_min_m = 55.0;  ///< block size (street centre to centre) range
  double block_max_m = 110.0;
  double street_half_min_m = 8.0;  ///< facade-to-centre half width range
  double street_half_max_m = 13.0;
  double open_area_probability = 0.15;   ///< a block that is a park or parking lot
  double gap_probability = 0.3;          ///< a gap (alley, driveway) after a building
  double parked_car_probability = 0.35;  ///< per 6.5 m kerb slot
  double moving_cars_per_street = 1.0;
  double pole_spacing_m = 25.0;
  double street_clutter_spacing_m = 4.0;  ///< signs, bins, bikes, bollards on sidewalks
  double tree_probability = 0.5;          ///< per pole slot, a tree (cluster) beside it
  double facade_reflectivity_db = 0.0;
  double car_reflectivity_db = 4.0;
  double kerb_reflectivity_db = -10.0;
  // Building frontage (suburbs: narrower houses set further back, fenced front yards).
  double building_width_min_m = 8.0;
  double building_width_max_m = 30.0;
  double setback_probability = 0.4;  ///< a building set back from the block edge by...
  double setback_min_m = 0.5;        ///< ... this to ...
  double setback_max_m = 4.0;        ///< ... this many metres
  double fence_probability = 0.0;    ///< per building: a low fence at the block edge
  // Seasons.
  double foliage_db = 0.0;  ///< added to tree reflectivity (leafless winter: negative)
  bool snow_banks = false;  ///< rough, non-occluding ploughed snow along every kerb
};

/// Seasons of the suburban presets.
enum class season { summer, autumn, winter, spring };

/// Boreas-like suburban route: two-lane residential streets (kerb 4.5-8 m right of the ego
/// lane), houses set back behind deep fenced yards, many trees, poles and parked cars, parks;
/// `winter` drops the foliage and adds snow banks at the kerbs. The narrow carriageway puts the
/// kerb, parked cars, poles and fences beside the vehicle, where the real newer-firmware frame
/// has its strongest returns (docs/simulator.md, "A near road edge in the suburbs").
[[nodiscard]] inline urban_parameters suburban_parameters(season s) {
  urban_parameters p;
  p.blocks_x = 5;
  p.blocks_y = 5;
  p.block_min_m = 70.0;
  p.block_max_m = 130.0;
  p.street_half_min_m = 9.5;  // block edge: a 6.5-10 m half carriageway plus the 3 m sidewalk
  p.street_half_max_m = 13.0;
  p.open_area_probability = 0.2;
  p.gap_probability = 0.7;
  p.parked_car_probability = 0.2;
  p.pole_spacing_m = 30.0;
  p.street_clutter_spacing_m = 12.0;  // fewer signs, bins and bikes than in a centre
  p.tree_probability = 0.8;
  p.building_width_min_m = 9.0;
  p.building_width_max_m = 16.0;
  p.setback_probability = 0.9;
  p.setback_min_m = 5.0;  // deep front yards: the houses stay where the wide streets had them
  p.setback_max_m = 10.0;
  p.fence_probability = 0.5;
  p.foliage_db = s == season::summer   ? 2.0
                 : s == season::autumn ? 0.0
                 : s == season::winter ? -5.0
                                       : -2.0;
  p.snow_banks = s == season::winter;
  return p;
}

/// The suburbs of the sim-F2 drives: `suburban_parameters` with the house fronts 0.5-3 m
/// behind the sidewalk (from 5-10 m), of wood and siding (-6 dB against the centre's masonry)
/// and parked cars on 0.8 of the kerb slots (from 0.2), so that more of each azimuth's
/// strongest returns lie within 20 m, as in the real newer-firmware frame (BFAR's F2 count
/// within 15 % of Table I). sim-F1 keeps `suburban_parameters`: on F1 the same streets lost IS
/// in the study (docs/simulator.md, "Close-set houses in the sim-F2 suburbs (session 16)").
[[nodiscard]] inline urban_parameters close_set_suburban_parameters(season s) {
  urban_parameters p = suburban_parameters(s);
  p.setback_min_m = 0.5;
  p.setback_max_m = 3.0;
  p.facade_reflectivity_db = -6.0;
  p.parked_car_probability = 0.8;
  return p;
}

/// A generated city: the scene and the streets a drive may follow.
struct urban_scene {
  sim::scene scene;
  road_network roads;
};

/// Builds a seeded city of blocks of buildings (facades with gaps, corners and roughness),
/// kerbside parked cars, moving cars, poles, trees and open areas.
[[nodiscard]] inline urban_scene generate_urban_scene(const urban_parameters& p,
                                                      std::uint64_t seed) {
  if (p.blocks_x < 1 || p.blocks_y < 1)
    throw input_error("urban_parameters.blocks_x/blocks_y", "need at least one block");
  if (!(p.block_min_m > 0.0) || !(p.block_max_m >= p.block_min_m))
    throw input_error("urban_parameters.block_min_m/block_max_m", "need 0 < min <= max");
  if (!(p.street_half_min_m > 3.0) || !(p.street_half_max_m >= p.street_half_min_m) ||
      !(2.0 * p.street_half_max_m + 10.0 < p.block_min_m))
    throw input_error("urban_parameters.street_half_min_m/street_half_max_m",
                      "need 3 < min <= max and blocks wider than the streets");
  if (!(p.building_width_min_m >= 2.0) || !(p.building_width_max_m >= p.building_width_min_m))
    throw input_error("urban_parameters.building_width_min_m/building_width_max_m",
                      "need 2 <= min <= max");
  if (!(p.setback_min_m >= 0.0) || !(p.setback_max_m >= p.setback_min_m))
    throw input_error("urban_parameters.setback_min_m/setback_max_m", "need 0 <= min <= max");
  if (!(p.setback_probability >= 0.0 && p.setback_probability <= 1.0) ||
      !(p.fence_probability >= 0.0 && p.fence_probability <= 1.0))
    throw input_error("urban_parameters.setback_probability/fence_probability",
                      "must be in [0, 1]");
  if (!std::isfinite(p.foliage_db))
    throw input_error("urban_parameters.foliage_db", "must be finite");
  random_stream rng(hash_counters(seed, 0x5CE7E));
  urban_scene out;
  auto& roads = out.roads;
  auto& sc = out.scene;
  // One extra ring of blocks around the drivable streets, so the city has no empty edge.
  double x = 0.0;
  for (std::size_t i = 0; i <= p.blocks_x + 2; ++i) {
    roads.xs.push_back(x);
    roads.half_width_x.push_back(rng.uniform(p.street_half_min_m, p.street_half_max_m));
    x += rng.uniform(p.block_min_m, p.block_max_m);
  }
  double y = 0.0;
  for (std::size_t j = 0; j <= p.blocks_y + 2; ++j) {
    roads.ys.push_back(y);
    roads.half_width_y.push_back(rng.uniform(p.street_half_min_m, p.street_half_max_m));
    y += rng.uniform(p.block_min_m, p.block_max_m);
  }
  using v2 = Eigen::Vector2d;
  const auto add_rect = [&](v2 c, v2 u, double half_len, double half_wid, double refl,
                            double rough) {
    const v2 n(-u.y(), u.x());
    sc.add_polygon({c + half_len * u + half_wid * n, c - half_len * u + half_wid * n,
                    c - half_len * u - half_wid * n, c + half_len * u - half_wid * n},
                   refl, rough);
  };
  // Blocks: buildings along each of the four sides, or an open area.
  for (std::size_t i = 0; i < p.blocks_x + 2; ++i) {
    for (std::size_t j = 0; j < p.blocks_y + 2; ++j) {
      const double x0 = roads.xs[i] + roads.half_width_x[i];
      const double x1 = roads.xs[i + 1] - roads.half_width_x[i + 1];
      const double y0 = roads.ys[j] + roads.half_width_y[j];
      const double y1 = roads.ys[j + 1] - roads.half_width_y[j + 1];
      // Kerbs: low, weak, non-occluding edges 3 m out from the block (sidewalk width).
      const std::size_t first_kerb = sc.walls.size();
      sc.add_polygon({{x0 - 3, y0 - 3}, {x1 + 3, y0 - 3}, {x1 + 3, y1 + 3}, {x0 - 3, y1 + 3}},
                     p.kerb_reflectivity_db, 0.05);
      for (std::size_t k = first_kerb; k < sc.walls.size(); ++k) sc.walls[k].occludes = false;
      if (p.snow_banks) {
        // Ploughed snow: a rough, fairly strong ridge just off the kerb, on the road side.
        const std::size_t first_bank = sc.walls.size();
        sc.add_polygon({{x0 - 3.6, y0 - 3.6},
                        {x1 + 3.6, y0 - 3.6},
                        {x1 + 3.6, y1 + 3.6},
                        {x0 - 3.6, y1 + 3.6}},
                       -6.0, 0.25);
        for (std::size_t k = first_bank; k < sc.walls.size(); ++k) sc.walls[k].occludes = false;
      }
      if (rng.bernoulli(p.open_area_probability)) {
        // Park: trees, a low fence on part of the edge, a few poles.
        const auto trees = 4 + rng.below(10);
        for (std::uint64_t t = 0; t < trees; ++t)
          sc.clusters.push_back({{rng.uniform(x0 + 3, x1 - 3), rng.uniform(y0 + 3, y1 - 3)},
                                 rng.uniform(1.5, 4.0),
                                 static_cast<std::uint32_t>(20 + rng.below(40)),
                                 rng.uniform(-16.0, -8.0) + p.foliage_db,
                                 rng.next_u64()});
        if (rng.bernoulli(0.5))
          sc.walls.push_back({{x0 + 2, y0 + 1}, {x1 - 2, y0 + 1}, -8.0, 0.03, false});
        continue;
      }
      // The four sides as (start, direction, length, inward normal).
      const v2 corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
      for (int side = 0; side < 4; ++side) {
        const v2 a = corners[side];
        const v2 b = corners[(side + 1) % 4];
        const double len = (b - a).norm();
        const v2 u = (b - a) / len;
        const v2 inward(-u.y(), u.x());
        double s = rng.uniform(0.0, 4.0);
        while (s < len - 6.0) {
          const double w =
              std::min(rng.uniform(p.building_width_min_m, p.building_width_max_m), len - s);
          // Drawn as "not set back" first, so the default city is the historical one.
          const double setback = rng.bernoulli(1.0 - p.setback_probability)
                                     ? 0.0
                                     : rng.uniform(p.setback_min_m, p.setback_max_m);
          if (p.fence_probability > 0.0 && rng.bernoulli(p.fence_probability))
            sc.walls.push_back(
                {a + s * u + 0.3 * inward, a + (s + w) * u + 0.3 * inward, -9.0, 0.04, false});
          const double depth = rng.uniform(8.0, 16.0);
          const v2 c = a + (s + w / 2) * u + (setback + depth / 2) * inward;
          add_rect(c, u, w / 2, depth / 2, p.facade_reflectivity_db + rng.uniform(-4.0, 3.0),
                   rng.uniform(0.02, 0.12));
          s += w;
          if (rng.bernoulli(p.gap_probability)) s += rng.uniform(2.0, 8.0);
        }
      }
    }
  }
  // Street furniture along every street: parked cars at the kerb, poles, trees, moving cars.
  // Nothing is parked inside a crossing (within the cross street's width plus 5 m).
  const auto in_crossing = [&](const v2& c) {
    bool near_x = false, near_y = false;
    for (std::size_t i = 0; i < roads.xs.size(); ++i)
      near_x = near_x || std::abs(c.x() - roads.xs[i]) < roads.half_width_x[i] + 5.0;
    for (std::size_t j = 0; j < roads.ys.size(); ++j)
      near_y = near_y || std::abs(c.y() - roads.ys[j]) < roads.half_width_y[j] + 5.0;
    return near_x && near_y;
  };
  const auto furnish = [&](v2 a, v2 b, double half) {
    const double len = (b - a).norm();
    const v2 u = (b - a) / len;
    const v2 n(-u.y(), u.x());
    for (double side : {-1.0, 1.0}) {
      const double kerb = half - 3.0;  // sidewalk 3 m wide
      for (double s = 12.0; s < len - 12.0; s += 6.5) {
        if (rng.bernoulli(p.parked_car_probability)) {
          const v2 c = a + s * u + side * (kerb - 1.1) * n;
          if (in_crossing(c)) continue;
          sc.boxes.push_back({c, std::atan2(u.y(), u.x()) + rng.normal(0.0, 0.03),
                              rng.uniform(4.0, 5.0), rng.uniform(1.7, 1.95),
                              p.car_reflectivity_db + rng.uniform(-3.0, 3.0)});
        }
      }
      for (double s = rng.uniform(5.0, p.pole_spacing_m); s < len - 5.0;
           s += p.pole_spacing_m * rng.uniform(0.7, 1.3)) {
        const v2 c = a + s * u + side * (kerb + 0.5) * n;
        if (in_crossing(c)) continue;
        sc.poles.push_back({c, rng.uniform(0.08, 0.2), rng.uniform(0.0, 8.0)});
        if (rng.bernoulli(p.tree_probability))
          sc.clusters.push_back({a + (s + 4.0) * u + side * (kerb + 1.5) * n, rng.uniform(1.2, 2.5),
                                 static_cast<std::uint32_t>(15 + rng.below(25)),
                                 rng.uniform(-14.0, -6.0) + p.foliage_db, rng.next_u64()});
      }
    }
    // Small street clutter: a few scatterers each, scattered over the sidewalks.
    for (double side : {-1.0, 1.0}) {
      for (double s = rng.uniform(0.0, p.street_clutter_spacing_m); s < len;
           s += p.street_clutter_spacing_m * rng.uniform(0.5, 1.5)) {
        const v2 c = a + s * u + side * (half - rng.uniform(0.3, 2.7)) * n;
        if (in_crossing(c)) continue;
        sc.clusters.push_back({c, rng.uniform(0.2, 0.6),
                               static_cast<std::uint32_t>(2 + rng.below(5)), rng.uniform(-8.0, 0.0),
                               rng.next_u64()});
      }
    }
    // Moving cars in the left lane (oncoming traffic), back and forth along the street.
    const double expected = p.moving_cars_per_street;
    for (int k = 0; k < 4 && rng.uniform() < expected / (k + 1.0); ++k) {
      const v2 c = a + rng.uniform(0.0, len * 0.3) * u + (roads.lane_offset_m + 0.5) * n;
      sc.boxes.push_back({c, std::atan2(u.y(), u.x()), 4.6, 1.85, p.car_reflectivity_db,
                          (len * rng.uniform(0.5, 0.7)) * u, rng.uniform(5.0, 12.0)});
    }
  };
  for (std::size_t i = 0; i < roads.xs.size(); ++i)
    furnish({roads.xs[i], roads.ys.front()}, {roads.xs[i], roads.ys.back()}, roads.half_width_x[i]);
  for (std::size_t j = 0; j < roads.ys.size(); ++j)
    furnish({roads.xs.front(), roads.ys[j]}, {roads.xs.back(), roads.ys[j]}, roads.half_width_y[j]);
  roads.drivable_margin = 1;
  return out;
}

}  // namespace radar_extract::sim
