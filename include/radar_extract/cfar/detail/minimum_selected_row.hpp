// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

#include <radar_extract/cfar/concepts.hpp>
#include <radar_extract/cfar/detail/switching_simd.hpp>
#include <radar_extract/cfar/detail/switching_split_sums.hpp>
#include <radar_extract/cfar/detail/vi_screen.hpp>
#include <radar_extract/cfar/minimum_selected.hpp>
#include <radar_extract/detail/simd/batch.hpp>
#include <radar_extract/detail/simd/bits.hpp>
#include <radar_extract/detail/simd/cpu.hpp>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace radar_extract::cfar {

namespace detail {

#if defined(__x86_64__) || defined(__i386__)
/// AVX2 body of flag_above_two_windows from CUT i: settled[g] gets the eight "cut <= S" bits
/// of CUTs i + 8g .. i + 8g + 7 while i + 8 <= end; returns where it stopped.
__attribute__((target("avx2"))) inline std::size_t settled_two_windows_avx2(
    const double* s1, const double* p1, const double* s2, const double* p2, const double* cut,
    double k, std::size_t i, std::size_t end, std::uint8_t* settled) noexcept {
  // No lambdas here: they would not inherit the target attribute.
  const __m256d kb = _mm256_set1_pd(k);
  for (; i + 8 <= end; i += 8) {
    int bits = 0;
    for (int q = 0; q < 8; q += 4) {
      const __m256d left = _mm256_add_pd(_mm256_loadu_pd(s1 + i + q), _mm256_loadu_pd(p1 + i + q));
      const __m256d right = _mm256_add_pd(_mm256_loadu_pd(s2 + i + q), _mm256_loadu_pd(p2 + i + q));
      const __m256d s = _mm256_mul_pd(_mm256_add_pd(left, right), kb);
      bits |= _mm256_movemask_pd(_mm256_cmp_pd(_mm256_loadu_pd(cut + i + q), s, _CMP_LE_OQ)) << q;
    }
    *settled++ = static_cast<std::uint8_t>(bits);
  }
  return i;
}
#endif

/// Calls `flagged(i)` for every i in [0, n) where NOT cut[i] <= ((s1[i] + p1[i]) + (s2[i] +
/// p2[i])) * k, i.e. where the CUT may exceed the scaled sum of its two split windows (NaN
/// included); the others are settled as not detected. Eight CUTs per mask byte, in chunks of
/// 64 bytes; an AVX2 body where the CPU runs it (`path`: as in detail/simd/batch.hpp).
template <class Flagged>
inline void flag_above_two_windows(
    const double* s1, const double* p1, const double* s2, const double* p2, const double* cut,
    double k, std::size_t n, Flagged&& flagged,
    radar_extract::detail::simd::path path = radar_extract::detail::simd::path::best) {
  namespace simd = radar_extract::detail::simd;
  using batch = simd::batch<double>;
  constexpr std::size_t bw = batch::size;
  constexpr std::size_t group = 8;
  constexpr std::size_t chunk = 64;  // mask bytes per chunk
  static_assert(group % bw == 0);
  const batch kb(k);
  std::uint8_t settled[chunk];
  std::size_t i = 0;
  if (path != simd::path::scalar) {
    for (; i + group <= n;) {
      const std::size_t end = std::min(n - (n - i) % group, i + chunk * group);
      std::size_t j = i;
#if defined(__x86_64__) || defined(__i386__)
      if (path == simd::path::best && simd::cpu_has_avx2_fma())
        j = settled_two_windows_avx2(s1, p1, s2, p2, cut, k, i, end, settled);
#endif
      for (; j < end; j += group) {
        std::uint64_t bits = 0;
        for (std::size_t q = 0; q < group; q += bw) {
          const batch left = batch::load_unaligned(s1 + j + q) + batch::load_unaligned(p1 + j + q);
          const batch right = batch::load_unaligned(s2 + j + q) + batch::load_unaligned(p2 + j + q);
          bits |= simd::bits(batch::load_unaligned(cut + j + q) <= (left + right) * kb) << q;
        }
        settled[(j - i) / group] = static_cast<std::uint8_t>(bits);
      }
      // (the complement of a group's bits once, not a negated mask per batch)
      for (std::size_t g = 0; g < (end - i) / group; ++g)
        for (unsigned above = ~unsigned{settled[g]} & 0xFFU; above != 0; above &= above - 1)
          flagged(i + g * group + static_cast<std::size_t>(std::countr_zero(above)));
      i = end;
    }
  }
  for (; i < n; ++i)
    if (!(cut[i] <= ((s1[i] + p1[i]) + (s2[i] + p2[i])) * k)) flagged(i);
}

}  // namespace detail

inline minimum_selected::split_windows minimum_selected::row_sums(const row_context& r) const {
  const std::size_t g = r.window.guard;
  const std::size_t w = r.window.cells;
  const std::size_t terms = w - m;
  const std::size_t lo = r.cuts.first - g - w;  // first bin any window touches
  const std::size_t hi = r.cuts.last + g + w;   // one past the last
  // Per-thread scratch, grown to the longest row and reused (no allocation per azimuth).
  thread_local std::vector<double> scratch;
  const std::size_t size = r.power.size() + 1;
  if (scratch.size() < 3 * size) scratch.resize(3 * size);
  double* const mins = scratch.data();
  double* const suf = mins + size;
  double* const pre = suf + size;
  const double* const p = r.power.data();
  detail::pairwise_min(p + lo, p + lo + m, mins + lo, hi - m - lo);
  // left window: mins[j-g-w ..+terms), right: mins[j+g+1 ..+terms), each suf[a] + pre[a+terms]
  detail::split_sums(mins, lo, hi - m, terms, suf, pre, [](double x) { return x; });
  return {.lag_suffix = suf + (r.cuts.first - g - w),
          .lag_prefix = pre + (r.cuts.first - g - w + terms),
          .lead_suffix = suf + (r.cuts.first + g + 1),
          .lead_prefix = pre + (r.cuts.first + g + 1 + terms),
          .scale = 1.0 / static_cast<double>(2 * terms)};
}

inline void minimum_selected::estimate_row(const row_context& r, std::span<double> z) const {
  const split_windows s = row_sums(r);
  detail::mean_of_two_windows(s.lag_suffix, s.lag_prefix, s.lead_suffix, s.lead_prefix, s.scale,
                              z.data(), r.cuts.size());
}

template <class Rule, class Decide>
inline bool minimum_selected::decide_row(const row_context& r, const Rule& rule,
                                         std::span<cell_state> states, Decide&& decide) const {
  if constexpr (LinearRule<Rule>) {
    const linear_form f = rule.linear();
    if (f.offset != 0.0 || f.skip_below_offset || !(f.scale >= 0.0) || r.cuts.empty()) return false;
    // The screen needs non-negative finite values (sums without cancellation or overflow,
    // within their rounding bound of the reference's sums).
    const std::size_t lo = r.cuts.first - r.window.guard - r.window.cells;
    const std::size_t hi = r.cuts.last + r.window.guard + r.window.cells;
    const detail::value_range v = r.table != nullptr && !r.levels.empty()
                                      ? detail::range_of(r.table->data(), r.table->size())
                                      : detail::range_of(r.power.data() + lo, hi - lo);
    const double cells = static_cast<double>(2 * r.window.cells);
    if (!v.ok || !(v.min >= 0.0) || !(v.max <= std::numeric_limits<double>::max() / (cells + 2.0)))
      return false;
    const split_windows s = row_sums(r);
    // cut <= T Z (1 - margin) <= T * (the reference's Z): not detected, and no near tie
    const double k = f.scale * s.scale * (1.0 - detail::vi_screen_margin(r.window.cells));
    std::fill(states.begin(), states.end(), cell_state::clear);
    const double* const sl = s.lag_suffix;
    const double* const pl = s.lag_prefix;
    const double* const sr = s.lead_suffix;
    const double* const pr = s.lead_prefix;
    detail::flag_above_two_windows(sl, pl, sr, pr, r.power.data() + r.cuts.first, k, r.cuts.size(),
                                   [&](std::size_t i) {
                                     // the Z estimate_row gives, decided per cell (near ties
                                     // re-decided on the cells)
                                     decide(i, ((sl[i] + pl[i]) + (sr[i] + pr[i])) * s.scale);
                                   });
    return true;
  }
  return false;
}

}  // namespace radar_extract::cfar
