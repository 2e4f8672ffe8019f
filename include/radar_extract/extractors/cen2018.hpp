// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include <radar_extract/concepts.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/extractors/detail/columns.hpp>
#include <radar_extract/extractors/detail/gaussian_kernel.hpp>
#include <radar_extract/extractors/detail/simd.hpp>
#include <radar_extract/extractors/fidelity.hpp>
#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::extractors {

/// @brief Cen 2018 (paper §III-11; vtr3 `Cen2018`). Per azimuth, in dB (`s = b/2`):
/// 1. bias removal `q = s - mean(s)` over the range window (bins outside keep raw dB);
/// 2. `p` = Gaussian smoothing of q along range, sigma = `sigma_bins` (w_binom), kernel
///    `int(6 sigma)` made odd, BORDER_REFLECT_101 at the row ends;
/// 3. `sigma_q = sqrt(sum 2q^2 / #)` over the negative q of the window (0.034 if none);
/// 4. attenuation `y = q(1 - nqp) + p(nqp - npp)` with `nqp = exp(-((q-p)/sigma_q)^2/2)`,
///    `npp = exp(-(p/sigma_q)^2/2)`; a bin is detected when `y > zq * sigma_q`;
/// 5. one point per run of detections at the run's mean bin.
/// Optional (paper; off by default): multipath removal (see `remove_multipath`).
///
/// `as_coded`: window `[int(minr/res), maxr/res)`, the mean divides by the double
/// `maxr/res - minr/res` (slightly off when that is fractional), the run still open at the end
/// of the window is dropped. `paper`: window by range, true mean, the last run is emitted.
/// Arithmetic is double throughout (the authors use float; their rounding is not reproduced).
/// `intensity` is the strongest sample of the run (byte scale).
struct cen2018 {
  double sigma_bins = 6.0;    ///< w_binom: Gaussian sigma in bins (Table I: F1 10, F2 6)
  double zq = 2.0;            ///< threshold factor (Table I: F1 2.75, F2 2)
  double min_range_m = 2.0;   ///< closest range tested
  double max_range_m = 80.0;  ///< farthest range tested
  fidelity mode = fidelity::as_coded;
  bool remove_multipath = false;    ///< drop weaker, farther peaks that look like a stronger one
  double multipath_distance = 0.2;  ///< d_thresh: descriptor distance below which a peak is a copy

  /// Throws input_error naming the first bad parameter.
  void validate() const {
    if (!(sigma_bins >= 0.5 && sigma_bins <= 1000.0))
      throw input_error("cen2018.sigma", "must be in [0.5, 1000] bins");
    if (!(zq > 0.0 && zq < 1e6)) throw input_error("cen2018.zq", "must be a positive number");
    if (!(multipath_distance >= 0.0 && multipath_distance < 1e6))
      throw input_error("cen2018.multipath_distance", "must be >= 0");
    detail::check_range_limits("cen2018", min_range_m, max_range_m);
  }

  /// Appends the points of `scan` to `out`.
  template <ScanSample Sample>
  void extract(const polar_scan_view<Sample>& scan, point_cloud& out) const;

 private:
  struct peak {
    double mean_bin;
    std::size_t centre;
    float intensity;
  };
  void multipath_filter(std::vector<peak>& peaks, const std::vector<double>& p_row,
                        std::size_t first, std::size_t last) const;
};

template <ScanSample Sample>
void cen2018::extract(const polar_scan_view<Sample>& scan, point_cloud& out) const {
  validate();
  if (scan.empty()) return;
  const std::size_t cols = scan.bin_count;
  const double res = scan.range_resolution;
  const auto win =
      detail::plain_columns(mode, min_range_m, max_range_m, res, scan.range_offset, cols);
  if (win.empty()) return;
  double n_mean = static_cast<double>(win.size());
  if (mode == fidelity::as_coded) {
    double mincol = min_range_m / res;
    if (mincol > static_cast<double>(cols) || mincol < 0) mincol = 0;
    double maxcol = max_range_m / res;
    if (maxcol > static_cast<double>(cols) || maxcol < 0) maxcol = static_cast<double>(cols);
    n_mean = maxcol - mincol;
  }
  const std::vector<double> w = detail::gaussian_kernel(sigma_bins);
  const std::size_t mu = w.size() / 2;
  const std::size_t n = win.size();
  // Symmetric float copy of the kernel for the fast approximate blur.
  std::vector<float> wf(mu + 1);
  for (std::size_t k = 0; k <= mu; ++k) wf[k] = static_cast<float>(w[mu + k]);

  std::vector<double> q(n + 2 * mu);  // q[t] is bin first - mu + t (reflected)
  std::vector<float> qf(n + 2 * mu);
  std::vector<float> pf(n);
  std::vector<double> p_exact(remove_multipath ? n : 0);
  std::vector<peak> peaks;
  const auto first = static_cast<std::ptrdiff_t>(win.first);

  for (std::size_t a = 0; a < scan.azimuth_count; ++a) {
    const Sample* row = scan.row(a).data();
    // 1. mean over the window; sums of half-integers are exact, so order does not matter.
    double sum = 0.0;
    double mean = 0.0;
    std::array<std::uint32_t, 256> hist{};
    if constexpr (std::is_same_v<Sample, std::uint8_t>) {
      // Two histograms halve the store-to-load chains of runs of equal bytes; the sum
      // comes from the histogram.
      std::array<std::uint32_t, 256> hist2{};
      std::size_t j = win.first;
      for (; j + 1 < win.last; j += 2) {
        ++hist[row[j]];
        ++hist2[row[j + 1]];
      }
      if (j < win.last) ++hist[row[j]];
      std::uint64_t isum = 0;
      for (std::size_t v = 0; v < 256; ++v) {
        hist[v] += hist2[v];
        isum += v * hist[v];
      }
      sum = static_cast<double>(isum) / 2.0;
    } else {
      for (std::size_t j = win.first; j < win.last; ++j) sum += static_cast<double>(row[j]) / 2.0;
    }
    mean = sum / n_mean;
    double max_abs_q = 0.0;
    for (std::size_t t = 0; t < q.size(); ++t) {
      // reflect_101 (a division) only off the row's ends.
      const std::ptrdiff_t jj =
          first - static_cast<std::ptrdiff_t>(mu) + static_cast<std::ptrdiff_t>(t);
      const std::size_t j = jj >= 0 && jj < static_cast<std::ptrdiff_t>(cols)
                                ? static_cast<std::size_t>(jj)
                                : detail::reflect_101(jj, cols);
      const double s = static_cast<double>(row[j]) / 2.0;
      q[t] = (j >= win.first && j < win.last) ? s - mean : s;
      qf[t] = static_cast<float>(q[t]);
      max_abs_q = std::max(max_abs_q, std::abs(q[t]));
    }
    // 3. sigma_q from the negative residuals of the window.
    double sq = 0.0;
    std::size_t neg = 0;
    if constexpr (std::is_same_v<Sample, std::uint8_t>) {
      for (int v = 0; v < 256; ++v) {
        const double d = v / 2.0 - mean;
        if (d < 0 && hist[static_cast<std::size_t>(v)] > 0) {
          sq += static_cast<double>(hist[static_cast<std::size_t>(v)]) * (2 * (d * d));
          neg += hist[static_cast<std::size_t>(v)];
        }
      }
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        const double v = q[i + mu];
        if (v < 0) {
          sq += 2 * (v * v);
          ++neg;
        }
      }
    }
    const double sigma_q = neg > 0 ? std::sqrt(sq / static_cast<double>(neg)) : 0.034;
    const double thres = zq * sigma_q;
    // 2. approximate blur in float (vectorises); exact double only where y could pass.
    detail::symmetric_blur(qf.data() + mu, n, wf.data(), mu, pf.data());
    // |pf - p| is below ~1e-5 max|q| (float rounding over <= 2001 taps); keep 10x headroom.
    const double margin = 1e-4 * (1.0 + max_abs_q) * (1.0 + static_cast<double>(w.size()) / 61.0);
    const auto exact_p = [&](std::size_t i) {
      double p = 0.0;
      for (std::size_t t = 0; t < w.size(); ++t) p += w[t] * q[i + t];
      return p;
    };
    // 4-5. detection and mean-bin grouping.
    peaks.clear();
    double run_sum = 0.0;
    std::size_t run_count = 0;
    Sample run_max{};
    std::size_t run_best = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double qv = q[i + mu];
      const double pa = static_cast<double>(pf[i]);
      const double bound = std::max(pa + margin, 0.0) + std::max(qv - pa + margin, 0.0);
      bool detected = false;
      if (bound > thres - 1e-9 * (1.0 + std::abs(qv))) {
        const double p = exact_p(i);
        const double zqp = (qv - p) / sigma_q;
        const double zp = p / sigma_q;
        const double nqp = std::exp(-0.5 * (zqp * zqp));
        const double npp = std::exp(-0.5 * (zp * zp));
        const double y = qv * (1 - nqp) + p * (nqp - npp);
        detected = y > thres;
      }
      const std::size_t j = win.first + i;
      if (detected) {
        if (run_count == 0 || row[j] > run_max) {
          run_max = row[j];
          run_best = j;
        }
        run_sum += static_cast<double>(j);
        ++run_count;
      } else if (run_count > 0) {
        peaks.push_back(
            {run_sum / static_cast<double>(run_count), run_best, static_cast<float>(run_max)});
        run_sum = 0.0;
        run_count = 0;
      }
    }
    if (run_count > 0 && mode == fidelity::paper)
      peaks.push_back(
          {run_sum / static_cast<double>(run_count), run_best, static_cast<float>(run_max)});
    if (remove_multipath && peaks.size() > 1) {
      for (std::size_t i = 0; i < n; ++i) p_exact[i] = exact_p(i);
      multipath_filter(peaks, p_exact, win.first, win.last);
    }
    for (const peak& pk : peaks) {
      out.push_back(make_point(scan.range_of_bin(pk.mean_bin), scan.azimuths_rad[a],
                               scan.timestamps_us[a], static_cast<std::uint32_t>(a), pk.intensity));
    }
  }
}

// Multipath copies repeat the shape of a nearer, stronger return farther out. Each peak's
// descriptor is the smoothed signal p around its strongest bin, made zero-mean and unit-norm;
// a peak is dropped when a stronger peak at a smaller range has a descriptor closer than
// `multipath_distance` (Euclidean). A simplification of Cen's wavelet comparison.
inline void cen2018::multipath_filter(std::vector<peak>& peaks, const std::vector<double>& p_row,
                                      std::size_t first, std::size_t last) const {
  const auto half = static_cast<std::ptrdiff_t>(std::max(4.0, 3.0 * sigma_bins));
  const std::size_t len = static_cast<std::size_t>(2 * half + 1);
  std::vector<std::vector<double>> desc(peaks.size(), std::vector<double>(len, 0.0));
  for (std::size_t k = 0; k < peaks.size(); ++k) {
    double m = 0.0;
    for (std::size_t t = 0; t < len; ++t) {
      const std::ptrdiff_t j =
          static_cast<std::ptrdiff_t>(peaks[k].centre) - half + static_cast<std::ptrdiff_t>(t);
      const bool inside =
          j >= static_cast<std::ptrdiff_t>(first) && j < static_cast<std::ptrdiff_t>(last);
      desc[k][t] = inside ? p_row[static_cast<std::size_t>(j) - first] : 0.0;
      m += desc[k][t];
    }
    m /= static_cast<double>(len);
    double norm = 0.0;
    for (double& v : desc[k]) {
      v -= m;
      norm += v * v;
    }
    norm = std::sqrt(norm);
    for (double& v : desc[k]) v = norm > 0 ? v / norm : 0.0;
  }
  std::vector<bool> drop(peaks.size(), false);
  for (std::size_t k = 0; k < peaks.size(); ++k) {
    for (std::size_t s = 0; s < k && !drop[k]; ++s) {  // s is nearer (peaks ascend in range)
      if (drop[s] || !(peaks[s].intensity > peaks[k].intensity)) continue;
      double d2 = 0.0;
      for (std::size_t t = 0; t < len; ++t)
        d2 += (desc[s][t] - desc[k][t]) * (desc[s][t] - desc[k][t]);
      if (std::sqrt(d2) < multipath_distance) drop[k] = true;
    }
  }
  std::size_t o = 0;
  for (std::size_t k = 0; k < peaks.size(); ++k)
    if (!drop[k]) peaks[o++] = peaks[k];
  peaks.resize(o);
}

static_assert(Extractor<cen2018, std::uint8_t> && Extractor<cen2018, float>);

}  // namespace radar_extract::extractors
