// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Line-by-line port of vtr3 Cen2019::run (extractors-as-coded.md §2.13), with the index guards
// the library adds and its tie-break (equal H: lower linear index first, via stable_sort).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <tuple>
#include <vector>

#include <radar_extract/extractors/cen2019.hpp>
#include <radar_extract/extractors/detail/cen2019_image.hpp>
#include <radar_extract/point_cloud.hpp>

#include "extractors/reference/plain.hpp"

namespace radar_extract::test::reference {

template <class Sample>
point_cloud cen2019(const polar_scan_view<Sample>& scan, const extractors::cen2019& x) {
  point_cloud out;
  const int rows = static_cast<int>(scan.azimuth_count);
  const int cols = static_cast<int>(scan.bin_count);
  const auto [mincol, maxcol] = x.limits(scan.range_resolution, scan.range_offset, scan.bin_count);
  auto at = [&](int a, int j) { return a * cols + j; };
  bool constant = true;  // the library's guard: a constant image gives no points
  for (std::size_t i = 1; i < scan.samples.size(); ++i)
    constant = constant && scan.samples[i] == scan.samples[0];
  if (constant) return out;
  std::vector<float> db(static_cast<std::size_t>(rows * cols));
  for (std::size_t i = 0; i < db.size(); ++i) db[i] = static_cast<float>(scan.samples[i]) * 0.5F;
  // Prewitt with REFLECT_101 on both axes.
  std::vector<float> mag(db.size());
  for (int a = 0; a < rows; ++a) {
    const float* u = db.data() + at(reflect101(a - 1, rows), 0);
    const float* m = db.data() + at(a, 0);
    const float* d = db.data() + at(reflect101(a + 1, rows), 0);
    for (int j = 0; j < cols; ++j) {
      const auto jm = static_cast<std::size_t>(reflect101(j - 1, cols));
      const auto jp = static_cast<std::size_t>(reflect101(j + 1, cols));
      mag[static_cast<std::size_t>(at(a, j))] =
          std::sqrt(extractors::detail::prewitt_mag2(u, m, d, jm, static_cast<std::size_t>(j), jp));
    }
  }
  float lo = std::numeric_limits<float>::infinity();
  float hi = -lo;
  for (std::size_t i = 0; i < mag.size(); ++i) {
    lo = mag[i] < lo ? mag[i] : lo;
    hi = mag[i] > hi ? mag[i] : hi;
  }
  const auto gmin = static_cast<double>(lo);
  const auto gmax = static_cast<double>(hi);
  const double scale =
      gmax - gmin > std::numeric_limits<double>::epsilon() ? 1.0 / (gmax - gmin) : 0.0;
  const double shift = -gmin * scale;
  double mean = 0;
  for (const float v : db) mean += static_cast<double>(v);
  mean /= static_cast<double>(db.size());
  std::vector<float> sp(db.size());
  std::vector<float> H(db.size());
  for (std::size_t i = 0; i < db.size(); ++i) {
    const auto g = static_cast<float>(static_cast<double>(mag[i]) * scale + shift);
    sp[i] = static_cast<float>(static_cast<double>(db[i]) - mean);
    H[i] = (1.0F - g) * sp[i];
  }
  std::vector<int> I(db.size());
  std::iota(I.begin(), I.end(), 0);
  std::stable_sort(I.begin(), I.end(), [&](int p, int q) {
    return H[static_cast<std::size_t>(p)] > H[static_cast<std::size_t>(q)];
  });

  std::size_t l = 0;
  std::size_t curr_idx = 0;
  long long check_points_count = 0;
  const auto max_bounded_points = static_cast<long long>(rows * (maxcol - mincol + 1));
  std::vector<int> R(db.size(), 1);  // 1 = unvisited, as the authors
  std::map<int, std::vector<std::pair<int, int>>> Q_Map;
  while (l < x.l_max && check_points_count < max_bounded_points) {
    if (curr_idx >= I.size()) break;  // guard: the code reads past the list
    const int raw_idx = I[curr_idx];
    const int a = raw_idx / cols;
    const int r = raw_idx % cols;
    curr_idx++;
    if (r > maxcol || r < mincol) continue;
    if (R[static_cast<std::size_t>(at(a, r))] == 1) {
      int r_low = r;
      int r_high = r;
      bool r_low_found = false;
      bool r_high_found = false;
      for (int k = r - 1; k >= mincol; --k) {
        if (sp[static_cast<std::size_t>(at(a, k))] < 0.0F) {
          r_low = k + 1;
          r_low_found = true;
          break;
        }
      }
      if (!r_low_found) r_low = static_cast<int>(mincol);
      for (int k = r + 1; k < maxcol; ++k) {
        if (sp[static_cast<std::size_t>(at(a, k))] < 0.0F) {
          r_high = k;
          r_high_found = true;
          break;
        }
      }
      if (!r_high_found) r_high = static_cast<int>(maxcol - 1);
      int nonzero = 0;
      for (int k = r_low; k <= r_high; ++k) nonzero += R[static_cast<std::size_t>(at(a, k))];
      if (nonzero == r_high - r_low + 1) {
        Q_Map[a].emplace_back(r_low, r_high);
        l++;
      }
      for (int k = r_low - 1; k <= r_high; ++k) {
        if (k >= 0 && k < cols) R[static_cast<std::size_t>(at(a, k))] = 0;  // guard k = -1
        check_points_count++;
      }
    }
  }
  for (auto& [a, ranges] : Q_Map) {
    for (auto& [r_low, r_high] : ranges) {
      const int range = r_high - r_low;
      if (range <= 0) continue;  // guard: empty cv::Range
      const int am = rows == 1 ? 0 : (a == 0 ? rows - 1 : a - 1);
      const int ap = rows == 1 ? 0 : (a == rows - 1 ? 0 : a + 1);
      int nz_minus = 0;
      int nz_plus = 0;
      for (int k = r_low; k < r_high; ++k) {
        nz_minus += R[static_cast<std::size_t>(at(am, k))];
        nz_plus += R[static_cast<std::size_t>(at(ap, k))];
      }
      if (nz_minus < range || nz_plus < range) {
        int max_r = r_low;
        for (int k = r_low; k < r_high; ++k)
          if (H[static_cast<std::size_t>(at(a, k))] > H[static_cast<std::size_t>(at(a, max_r))])
            max_r = k;
        const auto aa = static_cast<std::size_t>(a);
        out.push_back(make_point(scan.range_resolution * max_r + scan.range_offset,
                                 scan.azimuths_rad[aa], scan.timestamps_us[aa],
                                 static_cast<std::uint32_t>(a),
                                 static_cast<float>(scan.at(aa, static_cast<std::size_t>(max_r)))));
      }
    }
  }
  return out;
}

}  // namespace radar_extract::test::reference
