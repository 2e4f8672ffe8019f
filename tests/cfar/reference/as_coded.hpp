// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Plain, line-by-line port of the authors' vtr3 CFAR-family detectors (paper version), as
// described in extractors-as-coded.md §1.4, §1.5, §2.1-2.9. Deliberately naive: sorted
// vectors, per-CUT loops, the code's int/double column arithmetic, every quirk. The fast
// cfar::detector is proved equal to this.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <radar_extract/cfar/detail/authors_power.hpp>
#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>
#include <radar_extract/units.hpp>

namespace radar_extract::test::as_coded {

enum class kind { ca, cago, caso, os, tm, msca, is, vi, bfar };

struct params {
  double minr = 2.0;
  double maxr = 80.0;
  int width = 101;
  int guard = 5;
  double threshold = 1.0;         // T, beta_I, C_N
  double static_threshold = 0.0;  // BFAR z_s (normalised)
  int kstat = 50;
  int n1 = 30;
  int m = 8;
  double alpha = 0.075;
  int n_ti = 43;
  double k_vi = 5.0;
  double k_mr = 1.5;
};

template <class Sample>
point_cloud run(kind what, const params& prm, const polar_scan_view<Sample>& scan) {
  point_cloud out;
  const int rows = static_cast<int>(scan.azimuth_count);
  const int cols = static_cast<int>(scan.bin_count);
  const double res = scan.range_resolution;
  int width = prm.width;
  if (width % 2 == 0) width += 1;
  const int w2 = width / 2;
  const bool no_guard = what == kind::os || what == kind::tm;
  const int guard = no_guard ? 0 : prm.guard;
  double mincol = prm.minr / res + w2 + guard + 1;
  if (mincol > cols || mincol < 0) mincol = 0;
  double maxcol = prm.maxr / res - w2 - guard;
  if (maxcol > cols || maxcol < 0) maxcol = cols;
  // (the library additionally keeps windows inside the row; the tests use rows where the
  // authors' code stays inside anyway)
  const double static_power = std::pow(std::pow(10.0, 255.0 * prm.static_threshold / 20.0), 2);

  for (int i = 0; i < rows; ++i) {
    std::vector<double> P(static_cast<std::size_t>(cols));
    for (int j = 0; j < cols; ++j)
      P[static_cast<std::size_t>(j)] = units::byte_to_square_law_power(
          static_cast<double>(scan.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j))));
    auto at = [&](int j) { return P[static_cast<std::size_t>(j)]; };
    // OS decides on the authors' own float powers (cv::exp, oracle-checked in tests/oracle)
    const auto authors_at = [&](int j) {
      return cfar::detail::authors_square_law_power(
          static_cast<float>(scan.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j))));
    };
    bool os_detected = false;
    double peak_points = 0;
    int num_peak_points = 0;
    auto close_run = [&] {
      const double rho = res * peak_points / num_peak_points + scan.range_offset;
      out.push_back(make_point(rho, scan.azimuths_rad[static_cast<std::size_t>(i)],
                               scan.timestamps_us[static_cast<std::size_t>(i)],
                               static_cast<std::uint32_t>(i), 0.0F));
      peak_points = 0;
      num_peak_points = 0;
    };
    // running sums (CA, CAGO, CASO, BFAR), initialised at CUT mincol-1
    double left = 0;
    double right = 0;
    {
      const int j = static_cast<int>(mincol) - 1;
      for (int k = -w2 - guard; k < -guard; ++k) left += at(j + k);
      for (int k = guard + 1; k <= w2 + guard; ++k) right += at(j + k);
    }
    // sorted window (OS, TM), no guard, initialised at CUT mincol-1
    std::vector<std::pair<int, double>> window;
    if (no_guard) {
      const int j = static_cast<int>(mincol) - 1;
      for (int k = -w2; k < 0; ++k) window.emplace_back(j + k, at(j + k));
      for (int k = 1; k <= w2; ++k) window.emplace_back(j + k, at(j + k));
      std::sort(window.begin(), window.end(),
                [](const auto& a, const auto& b) { return a.second < b.second; });
    }
    for (int j = static_cast<int>(mincol); j < maxcol; ++j) {
      double thres = 0;
      if (what == kind::ca || what == kind::cago || what == kind::caso || what == kind::bfar) {
        left = left + at(j - guard - 1) - at(j - guard - w2 - 1);
        right = right + at(j + guard + w2) - at(j + guard);
        if (what == kind::ca) thres = prm.threshold * ((left + right) / (2 * w2));
        if (what == kind::cago) thres = prm.threshold * (std::max(left, right) / w2);
        if (what == kind::caso) thres = prm.threshold * (std::min(left, right) / w2);
        if (what == kind::bfar) {
          if (at(j) < static_power) continue;  // the code's "continue", before the run closes
          thres = prm.threshold * ((left + right) / (2 * w2)) + static_power;
        }
      } else if (no_guard) {
        window.erase(
            std::remove_if(window.begin(), window.end(),
                           [&](const auto& p) { return p.first == j || p.first == j - w2 - 1; }),
            window.end());
        const auto by_value = [](const auto& a, const auto& b) { return a.second < b.second; };
        auto prev = std::make_pair(j - 1, at(j - 1));
        window.insert(std::lower_bound(window.begin(), window.end(), prev, by_value), prev);
        auto next = std::make_pair(j + w2, at(j + w2));
        window.insert(std::lower_bound(window.begin(), window.end(), next, by_value), next);
        if (what == kind::os) {
          const float stat_f = authors_at(window[static_cast<std::size_t>(prm.kstat)].first);
          const auto thres_f = static_cast<float>(prm.threshold * static_cast<double>(stat_f));
          os_detected = authors_at(j) > thres_f;
        } else {
          const int n2 = prm.n1;  // the code sets N2 = N1
          double sum = 0;
          for (int k = prm.n1; k < static_cast<int>(window.size()) - n2; ++k)
            sum += window[static_cast<std::size_t>(k)].second;
          thres = prm.threshold * (sum / (static_cast<int>(window.size()) - prm.n1 - n2));
        }
      } else if (what == kind::msca) {
        double l = 0;
        for (int k = -w2 - guard; k <= -guard - prm.m - 1; ++k)
          l += std::min(at(j + k), at(j + k + prm.m));
        double r = 0;
        for (int k = guard + 1; k <= w2 + guard - prm.m; ++k)
          r += std::min(at(j + k), at(j + k + prm.m));
        thres = prm.threshold * ((l + r) / (2 * (w2 - prm.m)));
      } else if (what == kind::is) {
        int n_a = 0;
        int n_b = 0;
        double L0 = 0;
        double R0 = 0;
        double sumL = 0;
        double sumR = 0;
        for (int k = -w2 - guard; k < -guard; ++k) {
          sumL += at(j + k);
          if (at(j + k) < prm.alpha * at(j)) {
            ++n_a;
            L0 += at(j + k);
          }
        }
        for (int k = guard + 1; k <= w2 + guard; ++k) {
          sumR += at(j + k);
          if (at(j + k) < prm.alpha * at(j)) {
            ++n_b;
            R0 += at(j + k);
          }
        }
        // precedence exactly as written in the code
        if (n_a <= prm.n_ti && n_b <= prm.n_ti)
          thres = prm.threshold * (sumL + sumR / (2 * w2));
        else if (n_a > prm.n_ti && n_b > prm.n_ti)
          thres = prm.threshold * (L0 + R0 / (n_a + n_b));
        else if (n_a <= prm.n_ti && n_b > prm.n_ti)
          thres = prm.threshold * (sumL / w2);
        else
          thres = prm.threshold * (sumR / w2);
      } else if (what == kind::vi) {
        double sumL = 0, sumR = 0, sumL2 = 0, sumR2 = 0;
        for (int k = -w2 - guard; k < -guard; ++k) {
          sumL += at(j + k);
          sumL2 += at(j + k) * at(j + k);
        }
        for (int k = guard + 1; k <= w2 + guard; ++k) {
          sumR += at(j + k);
          sumR2 += at(j + k) * at(j + k);
        }
        const double vi_lead = 2 * w2 * sumR2 / (sumR * sumR);
        const double vi_lag = 2 * w2 * sumL2 / (sumL * sumL);
        const double mr = sumL / sumR;
        const bool var_lead = vi_lead > prm.k_vi;
        const bool var_lag = vi_lag > prm.k_vi;
        const bool diff = mr < 1.0 / prm.k_mr || mr > prm.k_mr;
        if (!var_lead && !var_lag && !diff)
          thres = prm.threshold * ((sumL + sumR) / (2 * w2));
        else if (!var_lead && !var_lag && diff)
          thres = prm.threshold * (std::max(sumL, sumR) / w2);
        else if (var_lead && !var_lag)
          thres = prm.threshold * (sumR / w2);  // the variable half
        else if (!var_lead && var_lag)
          thres = prm.threshold * (sumL / w2);
        else
          thres = prm.threshold * (std::min(sumL, sumR) / w2);
      }
      if (what == kind::os ? os_detected : at(j) > thres) {
        peak_points += j;
        num_peak_points += 1;
      } else if (num_peak_points > 0) {
        close_run();
      }
    }
    // a run still open here is dropped, as in the code
  }
  return out;
}

}  // namespace radar_extract::test::as_coded
