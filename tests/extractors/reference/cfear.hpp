// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Line-by-line port of vtr3 CFEAR_KStrong::run (extractors-as-coded.md §2.11): brute-force
// neighbourhoods, float arithmetic as in the code, a std::map instead of the unordered_map (the
// output is compared as a sorted set), the out-of-bounds azimuth read guarded. Only as coded.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include <radar_extract/extractors/cfear.hpp>
#include <radar_extract/point_cloud.hpp>

#include "extractors/reference/plain.hpp"

namespace radar_extract::test::reference {

template <class Sample>
point_cloud cfear(const polar_scan_view<Sample>& scan, const extractors::cfear& x) {
  point_cloud out;
  const int rows = static_cast<int>(scan.azimuth_count);
  const int cols = static_cast<int>(scan.bin_count);
  const auto res = static_cast<float>(scan.range_resolution);
  const double range_offset = scan.range_offset;
  const auto lim =
      coded_limits(x.min_range_m, x.max_range_m, scan.range_resolution, scan.bin_count);
  const float grid_size = 0.5F;
  struct pf_t {
    float x, y, intensity;
  };
  std::vector<pf_t> P_f;
  for (int i = 0; i < rows; ++i) {
    std::vector<std::pair<float, int>> intens;
    const auto thres = static_cast<float>(x.z_min);
    for (int j = static_cast<int>(lim.mincol); j < lim.maxcol; ++j) {
      const auto z = static_cast<float>(
          static_cast<double>(scan.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j))) /
          255.0);
      if (z >= thres) intens.emplace_back(z, j);
    }
    // As the authors: std::sort, unstable, comparator on z only.
    std::sort(intens.begin(), intens.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    for (int j = 0; j < static_cast<int>(x.k); ++j) {
      if (j >= static_cast<int>(intens.size())) break;
      const double az = scan.azimuths_rad[static_cast<std::size_t>(i)];
      const int bin = intens[static_cast<std::size_t>(j)].second;
      const auto cart_x = static_cast<float>(
          (static_cast<double>(static_cast<float>(bin) * res) + range_offset) * std::cos(az));
      const auto cart_y = static_cast<float>(
          (static_cast<double>(static_cast<float>(bin) * res) + range_offset) * std::sin(az));
      P_f.push_back({cart_x, cart_y,
                     static_cast<float>(
                         scan.at(static_cast<std::size_t>(i), static_cast<std::size_t>(bin)))});
    }
  }
  (void)cols;
  std::map<std::pair<float, float>, std::vector<pf_t>> P_d_points;
  for (const auto& p : P_f) {
    const int grid_x = static_cast<int>(p.x / grid_size);
    const int grid_y = static_cast<int>(p.y / grid_size);
    const float center_x = static_cast<float>(grid_x) * grid_size + grid_size / 2;
    const float center_y = static_cast<float>(grid_y) * grid_size + grid_size / 2;
    if (P_d_points.count({center_x, center_y})) continue;  // same key: same point set
    std::vector<pf_t> point_set;
    for (const auto& q : P_f) {
      const float dx = center_x - q.x;
      const float dy = center_y - q.y;
      const float diff = std::sqrt(dx * dx + dy * dy);
      if (static_cast<double>(diff) < x.r) point_set.push_back(q);
    }
    P_d_points[{center_x, center_y}] = point_set;
  }
  for (const auto& [grid_point, filtered] : P_d_points) {
    const int N_f = static_cast<int>(filtered.size());
    if (N_f < 6) continue;
    float mx = 0.0F, my = 0.0F;
    double isum = 0;
    for (const auto& p : filtered) {
      mx += p.x;
      my += p.y;
      isum += static_cast<double>(p.intensity);
    }
    mx /= static_cast<float>(N_f);
    my /= static_cast<float>(N_f);
    float sxx = 0.0F, syy = 0.0F, sxy = 0.0F;
    for (const auto& p : filtered) {
      const float dx = p.x - mx;
      const float dy = p.y - my;
      sxx += dx * dx;
      syy += dy * dy;
      sxy += dx * dy;
    }
    const auto nm1 = static_cast<float>(N_f - 1);
    Eigen::Matrix2d cov;
    cov << static_cast<double>(sxx / nm1), static_cast<double>(sxy / nm1),
        static_cast<double>(sxy / nm1), static_cast<double>(syy / nm1);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(cov, Eigen::EigenvaluesOnly);
    const Eigen::Vector2d ev = solver.eigenvalues();
    const auto max_eigen = static_cast<float>(ev.maxCoeff());
    const auto min_eigen = static_cast<float>(ev.minCoeff());
    if (static_cast<double>(max_eigen / min_eigen) > 10e5) continue;
    const float dist = std::sqrt(mx * mx + my * my);
    const double theta = std::atan2(static_cast<double>(my), static_cast<double>(mx));
    double ang = std::fmod(theta, 2 * std::numbers::pi);
    if (ang < 0) ang += 2 * std::numbers::pi;
    int index = static_cast<int>(std::floor(ang * rows / (2 * std::numbers::pi))) % rows;
    auto az = [&](int k) {
      return k < rows ? scan.azimuths_rad[static_cast<std::size_t>(k)] : 1e300;  // guarded
    };
    double a1 = az(index);
    double a2 = az(index + 1);
    if (a1 > ang) {
      if (index >= 1) {
        index--;
        a1 = az(index);
        a2 = az(index + 1);
      }
    }
    if (a2 < ang) {
      if (index < rows - 1) {
        index++;
        a1 = az(index);
        a2 = az(index + 1);
      }
    }
    std::int64_t time = 0;
    if (index <= 0) {
      time = scan.timestamps_us[0];
      index = 0;
    } else if (index >= rows - 1) {
      time = scan.timestamps_us[static_cast<std::size_t>(rows - 1)];
      index = rows - 1;
    } else {
      const std::int64_t t1 = scan.timestamps_us[static_cast<std::size_t>(index)];
      const std::int64_t t2 = scan.timestamps_us[static_cast<std::size_t>(index + 1)];
      time = a2 != a1
                 ? static_cast<std::int64_t>(static_cast<double>(t1) +
                                             static_cast<double>(t2 - t1) * (ang - a1) / (a2 - a1))
                 : t1;
    }
    out.push_back(make_point(static_cast<double>(dist), ang, time,
                             static_cast<std::uint32_t>(index), static_cast<float>(isum / N_f)));
  }
  return out;
}

}  // namespace radar_extract::test::reference
