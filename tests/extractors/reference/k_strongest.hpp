// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Line-by-line port of vtr3 KStrongest::run (extractors-as-coded.md §2.10).
#include <algorithm>
#include <utility>
#include <vector>

#include <radar_extract/extractors/k_strongest.hpp>
#include <radar_extract/point_cloud.hpp>

#include "extractors/reference/plain.hpp"

namespace radar_extract::test::reference {

/// `stable`: std::stable_sort, i.e. ties keep column order (the library's tie-break);
/// otherwise std::sort exactly as the authors (tie order unspecified).
template <class Sample>
point_cloud k_strongest(const polar_scan_view<Sample>& scan, const extractors::k_strongest& x,
                        bool stable) {
  point_cloud out;
  const int rows = static_cast<int>(scan.azimuth_count);
  const int cols = static_cast<int>(scan.bin_count);
  const double res = scan.range_resolution;
  const auto lim = coded_limits(x.min_range_m, x.max_range_m, res, scan.bin_count);
  for (int i = 0; i < rows; ++i) {
    std::vector<std::pair<float, int>> intens;
    const auto thres = static_cast<float>(x.z_min);
    for (int j = 0; j < cols; ++j) {
      if (!in_window(x.mode, j, lim, x.min_range_m, x.max_range_m, res, scan.range_offset))
        continue;
      const double sample =
          static_cast<double>(scan.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j)));
      const auto z = static_cast<float>(sample / 255.0);
      if (z >= thres) intens.emplace_back(z, j);
    }
    const auto desc = [](const std::pair<float, int>& a, const std::pair<float, int>& b) {
      return a.first > b.first;
    };
    if (stable)
      std::stable_sort(intens.begin(), intens.end(), desc);
    else
      std::sort(intens.begin(), intens.end(), desc);
    for (int j = 0; j < static_cast<int>(x.k); ++j) {
      if (j >= static_cast<int>(intens.size())) break;
      const int bin = intens[static_cast<std::size_t>(j)].second;
      const auto a = static_cast<std::size_t>(i);
      out.push_back(make_point(bin * res + scan.range_offset, scan.azimuths_rad[a],
                               scan.timestamps_us[a], static_cast<std::uint32_t>(i),
                               static_cast<float>(scan.at(a, static_cast<std::size_t>(bin)))));
    }
  }
  return out;
}

}  // namespace radar_extract::test::reference
