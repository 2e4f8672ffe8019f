// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Plain textbook CFAR (Section III of the paper, as docs/cfar.md reads it): per CUT, copy
// the reference cells, compute Z the obvious way, compare, group runs at their mean bin and
// keep a run still open at the end. The fast detector in paper fidelity is proved equal.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>
#include <radar_extract/units.hpp>

namespace radar_extract::test::paper {

enum class kind { ca, cago, caso, os, tm, msca, is, vi, bfar };

struct params {
  double minr = 2.0;
  double maxr = 80.0;
  std::size_t cells = 50;  // per side
  std::size_t guard = 5;
  double t = 1.0;
  double b_db = 0.0;     // BFAR
  std::size_t k = 50;    // OS, 1-based
  std::size_t n1 = 30;   // TM
  std::size_t n2 = 30;   // TM
  std::size_t m = 8;     // MSCA
  double alpha = 0.075;  // IS
  std::size_t interferers = 6;
  bool literal = true;  // IS: the text's means, or the code's half-window sums (false)
  double k_vi = 5.0;
  double k_mr = 1.5;
};

inline double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

inline double clutter(kind what, const params& p, const std::vector<double>& lag,
                      const std::vector<double>& lead, double cut) {
  std::vector<double> all(lag);
  all.insert(all.end(), lead.begin(), lead.end());
  switch (what) {
    case kind::ca:
    case kind::bfar:
      return mean(all);
    case kind::cago:
      return std::max(mean(lag), mean(lead));
    case kind::caso:
      return std::min(mean(lag), mean(lead));
    case kind::os:
      std::sort(all.begin(), all.end());
      return all[p.k - 1];
    case kind::tm: {
      std::sort(all.begin(), all.end());
      return mean(std::vector<double>(all.begin() + static_cast<std::ptrdiff_t>(p.n1),
                                      all.end() - static_cast<std::ptrdiff_t>(p.n2)));
    }
    case kind::msca: {
      std::vector<double> mins;
      for (const auto* half : {&lag, &lead})
        for (std::size_t i = 0; i + p.m < half->size(); ++i)
          mins.push_back(std::min((*half)[i], (*half)[i + p.m]));
      return mean(mins);
    }
    case kind::is: {
      std::vector<double> clean;
      std::size_t ia = 0, ib = 0;
      for (double x : lag) (x > p.alpha * cut) ? ++ia : (clean.push_back(x), 0U);
      for (double x : lead) (x > p.alpha * cut) ? ++ib : (clean.push_back(x), 0U);
      if (!p.literal) {  // the code's precedence: the first term is a half's sum, not mean
        std::vector<double> clean_lag;
        std::vector<double> clean_lead;
        for (double x : lag)
          if (!(x > p.alpha * cut)) clean_lag.push_back(x);
        for (double x : lead)
          if (!(x > p.alpha * cut)) clean_lead.push_back(x);
        const auto n = static_cast<double>(clean.size());
        if (ia <= p.interferers && ib <= p.interferers)
          return std::accumulate(clean_lag.begin(), clean_lag.end(), 0.0) +
                 std::accumulate(clean_lead.begin(), clean_lead.end(), 0.0) / n;
        if (ia > p.interferers && ib > p.interferers)
          return std::accumulate(lag.begin(), lag.end(), 0.0) +
                 std::accumulate(lead.begin(), lead.end(), 0.0) / static_cast<double>(all.size());
      }
      if (ia <= p.interferers && ib <= p.interferers) return mean(clean);
      if (ia > p.interferers && ib > p.interferers) return mean(all);
      return ia > p.interferers ? mean(lag) : mean(lead);  // the half that violated I
    }
    case kind::vi: {
      const auto vi = [](const std::vector<double>& h) {
        double s = 0, s2 = 0;
        for (double x : h) {
          s += x;
          s2 += x * x;
        }
        return static_cast<double>(h.size()) * s2 / (s * s);
      };
      const bool var_lead = vi(lead) > p.k_vi;
      const bool var_lag = vi(lag) > p.k_vi;
      const double mr = mean(lag) / mean(lead);
      const bool different = mr < 1.0 / p.k_mr || mr > p.k_mr;
      if (!var_lead && !var_lag) return different ? std::max(mean(lag), mean(lead)) : mean(all);
      if (var_lead && var_lag) return std::min(mean(lag), mean(lead));
      return var_lead ? mean(lag) : mean(lead);  // the homogeneous half
    }
  }
  return 0.0;
}

template <class Sample>
point_cloud run(kind what, const params& p, const polar_scan_view<Sample>& scan) {
  point_cloud out;
  const std::size_t reach = p.guard + p.cells;
  const double b = units::byte_to_square_law_power(2.0 * p.b_db);
  for (std::size_t a = 0; a < scan.azimuth_count; ++a) {
    std::vector<double> P(scan.bin_count);
    for (std::size_t j = 0; j < scan.bin_count; ++j)
      P[j] = units::byte_to_square_law_power(static_cast<double>(scan.at(a, j)));
    std::vector<std::size_t> run;
    const auto close = [&] {
      double s = 0;
      for (auto j : run) s += static_cast<double>(j);
      const double bin = s / static_cast<double>(run.size());
      out.push_back(make_point(scan.range_of_bin(bin), scan.azimuths_rad[a], scan.timestamps_us[a],
                               static_cast<std::uint32_t>(a), 0.0F));
      run.clear();
    };
    for (std::size_t j = 0; j < scan.bin_count; ++j) {
      const double range = scan.range_of_bin(static_cast<double>(j));
      if (range < p.minr || range > p.maxr) continue;
      if (j < reach + 1 || j + reach >= scan.bin_count) continue;  // window inside the row
      const std::vector<double> lag(P.begin() + static_cast<std::ptrdiff_t>(j - reach),
                                    P.begin() + static_cast<std::ptrdiff_t>(j - p.guard));
      const std::vector<double> lead(P.begin() + static_cast<std::ptrdiff_t>(j + p.guard + 1),
                                     P.begin() + static_cast<std::ptrdiff_t>(j + reach + 1));
      const double z = clutter(what, p, lag, lead, P[j]);
      const double s = what == kind::bfar ? p.t * z + b : p.t * z;
      if (P[j] > s) {
        run.push_back(j);
      } else if (!run.empty()) {
        close();
      }
    }
    if (!run.empty()) close();  // the paper keeps the last run
  }
  return out;
}

}  // namespace radar_extract::test::paper
