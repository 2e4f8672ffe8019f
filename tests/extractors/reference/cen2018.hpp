// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Line-by-line port of vtr3 Cen2018::run (extractors-as-coded.md §2.12), in double and with
// s = b/2 exactly (the authors' float/OpenCV rounding is not reproduced).
#include <cmath>
#include <vector>

#include <radar_extract/extractors/cen2018.hpp>
#include <radar_extract/point_cloud.hpp>

#include "extractors/reference/plain.hpp"

namespace radar_extract::test::reference {

template <class Sample>
point_cloud cen2018(const polar_scan_view<Sample>& scan, const extractors::cen2018& x) {
  point_cloud out;
  const int rows = static_cast<int>(scan.azimuth_count);
  const int cols = static_cast<int>(scan.bin_count);
  const double res = scan.range_resolution;
  const bool coded = x.mode == extractors::fidelity::as_coded;
  const auto lim = coded_limits(x.min_range_m, x.max_range_m, res, scan.bin_count);
  auto inside = [&](int j) {
    return in_window(x.mode, j, lim, x.min_range_m, x.max_range_m, res, scan.range_offset);
  };
  int count = 0;
  for (int j = 0; j < cols; ++j) count += inside(j) ? 1 : 0;
  const double N = coded ? lim.maxcol - lim.mincol : count;

  int fsize = static_cast<int>(x.sigma_bins * 2 * 3);
  if (fsize % 2 == 0) fsize += 1;
  const int mu = fsize / 2;
  std::vector<double> filter(static_cast<std::size_t>(fsize));
  double fs = 0;
  for (int t = 0; t < fsize; ++t) {
    const double d = t - (fsize - 1) * 0.5;
    filter[static_cast<std::size_t>(t)] = std::exp(-0.5 * d * d / (x.sigma_bins * x.sigma_bins));
    fs += filter[static_cast<std::size_t>(t)];
  }
  for (double& v : filter) v /= fs;

  for (int i = 0; i < rows; ++i) {
    const auto a = static_cast<std::size_t>(i);
    std::vector<double> q(static_cast<std::size_t>(cols));
    for (int j = 0; j < cols; ++j)
      q[static_cast<std::size_t>(j)] =
          static_cast<double>(scan.at(a, static_cast<std::size_t>(j))) / 2.0;
    double mean = 0;
    for (int j = 0; j < cols; ++j)
      if (inside(j)) mean += q[static_cast<std::size_t>(j)];
    mean /= N;
    for (int j = 0; j < cols; ++j)
      if (inside(j)) q[static_cast<std::size_t>(j)] -= mean;
    std::vector<double> p(static_cast<std::size_t>(cols), 0.0);
    for (int j = 0; j < cols; ++j) {
      if (!inside(j)) continue;  // p is only read inside the window
      double acc = 0;
      for (int t = 0; t < fsize; ++t)
        acc += filter[static_cast<std::size_t>(t)] *
               q[static_cast<std::size_t>(reflect101(j + t - mu, cols))];
      p[static_cast<std::size_t>(j)] = acc;
    }
    double sigma_q = 0;
    int nonzero = 0;
    for (int j = 0; j < cols; ++j) {
      if (!inside(j)) continue;
      const double n = q[static_cast<std::size_t>(j)];
      if (n < 0) {
        sigma_q += 2 * (n * n);
        nonzero++;
      }
    }
    sigma_q = nonzero ? std::sqrt(sigma_q / nonzero) : 0.034;
    const double thres = x.zq * sigma_q;
    double peak_points = 0;
    int num_peak_points = 0;
    double run_max = 0;
    auto emit = [&] {
      out.push_back(make_point(res * peak_points / num_peak_points + scan.range_offset,
                               scan.azimuths_rad[a], scan.timestamps_us[a],
                               static_cast<std::uint32_t>(i), static_cast<float>(run_max)));
    };
    for (int j = 0; j < cols; ++j) {
      if (!inside(j)) continue;
      const double qv = q[static_cast<std::size_t>(j)];
      const double pv = p[static_cast<std::size_t>(j)];
      const double zqp = (qv - pv) / sigma_q;
      const double zp = pv / sigma_q;
      const double nqp = std::exp(-0.5 * (zqp * zqp));
      const double npp = std::exp(-0.5 * (zp * zp));
      const double b = nqp - npp;
      const double y = qv * (1 - nqp) + pv * b;
      const double sample = static_cast<double>(scan.at(a, static_cast<std::size_t>(j)));
      if (y > thres) {
        if (num_peak_points == 0 || sample > run_max) run_max = sample;
        peak_points += j;
        num_peak_points += 1;
      } else if (num_peak_points > 0) {
        emit();
        peak_points = 0;
        num_peak_points = 0;
      }
    }
    if (num_peak_points > 0 && !coded) emit();  // as coded: the open run is dropped
  }
  return out;
}

}  // namespace radar_extract::test::reference
