// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include <radar_extract/extractors/detail/simd.hpp>

namespace radar_extract::extractors::detail {

/// @brief Nested boxes `[i - r_k, i + r_k]` over Cen 2018's kernel and the kernel mass of each
/// band `r_{k-1} < |t| <= r_k` (band 0 is the centre tap). Since every weight is positive, the
/// blur of a row lies between the band-mass-weighted box minima and maxima: a bound on p that
/// needs only sliding extrema, no multiplication per tap.
struct cen2018_bands {
  std::vector<std::size_t> radius;   ///< r_0 = 0 < r_1 < ... < r_K = mu
  std::vector<std::size_t> level;    ///< ladder level j of each box: 2^j <= 2 r + 1 < 2^(j+1)
  std::vector<double> mass;          ///< kernel mass of each band (sums to 1)
  std::vector<std::uint32_t> fixed;  ///< ceil(mass * 65536 * (1 + 1e-12)): 16-bit weights
  std::size_t levels = 0;            ///< ladder levels needed (largest `level`)

  /// Bands of the odd symmetric kernel `w` (as detail::gaussian_kernel returns it): radii 0,
  /// mu/3 (about sigma) and mu. More bands exclude slightly more cells but cost more than the
  /// blur they save (measured on Oxford scans: 3 bands beat 2, 4, 5 or 6).
  explicit cen2018_bands(const std::vector<double>& w) {
    const std::size_t mu = w.size() / 2;
    radius.push_back(0);
    if (mu / 3 > 0) radius.push_back(mu / 3);
    if (mu > mu / 3) radius.push_back(mu);
    std::size_t prev = 0;
    for (std::size_t k = 0; k < radius.size(); ++k) {
      double m = k == 0 ? w[mu] : 0.0;
      for (std::size_t t = prev + 1; k > 0 && t <= radius[k]; ++t) m += w[mu - t] + w[mu + t];
      prev = radius[k];
      mass.push_back(m);
      fixed.push_back(static_cast<std::uint32_t>(std::ceil(m * 65536.0 * (1.0 + 1e-12))));
      std::size_t j = 0;
      while ((std::size_t{2} << j) <= 2 * radius[k] + 1) ++j;
      level.push_back(j);
      levels = std::max(levels, j);
    }
  }
};

/// Per-row scratch of the screen, reused across rows and scans.
template <class Sample>
struct cen2018_screen_scratch {
  std::vector<Sample> hi;         ///< ladder of sliding maxima, levels 1.. (level 0 = the row)
  std::vector<Sample> lo;         ///< ladder of sliding minima
  std::vector<float> upper;       ///< generic path: sum_k mass_k * max over box k
  std::vector<float> spread;      ///< generic path: sum_k mass_k * (v_i - min over box k)
  std::vector<fixed_band> fixed;  ///< 8-bit path: the boxes in fixed point
};

/// @brief Cen 2018's rigorous pre-screen of one row `v[0, len)` (samples of the window, all
/// taps of the interior cells inside it, so `q = v/2 - mean` there). With p the exact blur,
/// `y = f(q-p) + f(p) <= max(p, 0) + max(q-p, 0)` (f(x) = x(1 - exp(-x^2/2 sigma^2))), convex in
/// p, so with `p` in `[LB, UB]` (band-weighted box minima/maxima, both bracketing q):
/// `y <= thres` whenever `UB <= thres` and `q - LB <= thres`, i.e. in sample units
/// `upper = sum_k m_k max_k <= upper_limit` and `spread = sum_k m_k (v_i - min_k) <= spread_limit`.
/// Appends to `candidates` (ascending) every cell that may fail that test, plus every cell within
/// mu of either end (their taps leave the window). 8-bit rows use 16-bit fixed point with weights
/// rounded up and the per-term floor charged to the limit; other samples use float sums, whose
/// rounding (< 2^-22 K max|v|) the caller puts into the limits.
template <class Sample>
void cen2018_screen_row(const Sample* v, std::size_t len, const cen2018_bands& bands,
                        double upper_limit, double spread_limit, cen2018_screen_scratch<Sample>& s,
                        std::vector<std::uint32_t>& candidates) {
  const std::size_t mu = bands.radius.back();
  if (len <= 2 * mu) {
    for (std::size_t i = 0; i < len; ++i) candidates.push_back(static_cast<std::uint32_t>(i));
    return;
  }
  // Ladder: level j holds the extrema of v[x, x + 2^j) for x <= len - 2^j.
  s.hi.resize(bands.levels * len);
  s.lo.resize(bands.levels * len);
  for (std::size_t j = 1; j <= bands.levels; ++j) {
    const Sample* ph = j == 1 ? v : s.hi.data() + (j - 2) * len;
    const Sample* pl = j == 1 ? v : s.lo.data() + (j - 2) * len;
    Sample* h = s.hi.data() + (j - 1) * len;
    Sample* l = s.lo.data() + (j - 1) * len;
    const std::size_t half = std::size_t{1} << (j - 1);
    const std::size_t count = len - 2 * half + 1;
    if constexpr (std::is_same_v<Sample, std::uint8_t>) {
      extrema_step(ph, pl, half, count, h, l);
    } else {
      for (std::size_t x = 0; x < count; ++x) {
        h[x] = std::max(ph[x], ph[x + half]);
        l[x] = std::min(pl[x], pl[x + half]);
      }
    }
  }
  const std::size_t b = mu;
  const std::size_t e = len - mu;
  const auto level_ptr = [&](std::vector<Sample>& ladder, std::size_t j) {
    return j == 0 ? v : ladder.data() + (j - 1) * len;
  };
  for (std::size_t i = 0; i < b; ++i) candidates.push_back(static_cast<std::uint32_t>(i));
  bool fixed_ok = std::is_same_v<Sample, std::uint8_t>;
  for (const std::uint32_t f : bands.fixed) fixed_ok = fixed_ok && f <= 65535;
  if constexpr (std::is_same_v<Sample, std::uint8_t>) {
    if (fixed_ok) {
      s.fixed.clear();
      for (std::size_t k = 0; k < bands.radius.size(); ++k) {
        const std::size_t j = bands.level[k];
        s.fixed.push_back({level_ptr(s.hi, j), level_ptr(s.lo, j), bands.radius[k],
                           2 * bands.radius[k] + 1 - (std::size_t{1} << j),
                           static_cast<std::uint16_t>(bands.fixed[k])});
      }
      // Each term's floor loses < 1/256 sample: charge K of them to the limits.
      const auto terms = static_cast<double>(bands.radius.size());
      const double lu = std::floor(256.0 * upper_limit) - terms;
      const double ls = std::floor(256.0 * spread_limit) - terms;
      if (lu < 0 || ls < 0) {
        for (std::size_t i = b; i < e; ++i) candidates.push_back(static_cast<std::uint32_t>(i));
      } else {
        fixed_band_screen(v, b, e, s.fixed, static_cast<std::uint32_t>(std::min(lu, 65535.0)),
                          static_cast<std::uint32_t>(std::min(ls, 65535.0)), candidates);
      }
    }
  }
  if (!fixed_ok) {
    s.upper.resize(len);
    s.spread.resize(len);
    float* up = s.upper.data();
    float* sp = s.spread.data();
    const auto m0 = static_cast<float>(bands.mass[0]);
    for (std::size_t i = b; i < e; ++i) {
      up[i] = m0 * static_cast<float>(v[i]);
      sp[i] = 0.0F;
    }
    for (std::size_t k = 1; k < bands.radius.size(); ++k) {
      const std::size_t r = bands.radius[k];
      const std::size_t j = bands.level[k];
      const Sample* h = level_ptr(s.hi, j);
      const Sample* l = level_ptr(s.lo, j);
      // Box [i - r, i + r] = [i - r, i - r + 2^j) united with [i + r + 1 - 2^j, i + r + 1).
      const std::size_t shift = 2 * r + 1 - (std::size_t{1} << j);
      const auto m = static_cast<float>(bands.mass[k]);
      for (std::size_t i = b; i < e; ++i) {
        const Sample mx = std::max(h[i - r], h[i - r + shift]);
        const Sample mn = std::min(l[i - r], l[i - r + shift]);
        up[i] += m * static_cast<float>(mx);
        sp[i] += m * static_cast<float>(v[i] - mn);
      }
    }
    const auto ul = static_cast<float>(upper_limit);
    const auto sl = static_cast<float>(spread_limit);
    for (std::size_t i = b; i < e; ++i)
      if (!(up[i] <= ul && sp[i] <= sl)) candidates.push_back(static_cast<std::uint32_t>(i));
  }
  for (std::size_t i = e; i < len; ++i) candidates.push_back(static_cast<std::uint32_t>(i));
}

}  // namespace radar_extract::extractors::detail
