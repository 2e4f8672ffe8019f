// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The extractors layer's vector kernels (K-strongest, Cen 2018), each written once over the
// toolkit's batches (detail/simd/) with its scalar tail. Four Cen 2018 kernels also have an
// AVX2 variant of their vector loop, chosen at run time (`simd::path::best`): measured,
// Cen 2018 takes 1.65 ms per Oxford scan without them and 1.32 ms with them
// (docs/performance.md, "SIMD"), and xsimd 8.1 has no AVX2 batch in the library's baseline
// x86-64 build, so these loops are written in AVX2 intrinsics. `simd::path::vector` runs
// the batch loop and `simd::path::scalar` the tail alone; the tests compare all three.
#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <type_traits>
#include <vector>

#include <radar_extract/detail/simd/batch.hpp>
#include <radar_extract/detail/simd/bits.hpp>
#include <radar_extract/detail/simd/bytes.hpp>
#include <radar_extract/detail/simd/cpu.hpp>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace radar_extract::extractors::detail {

namespace simd = radar_extract::detail::simd;

/// Index of the first byte of p[0, n) that is >= t, or n. Skips whole SIMD blocks of weak
/// bins, which is most of a radar row.
[[nodiscard]] inline std::size_t first_at_least(const std::uint8_t* p, std::size_t n,
                                                std::uint8_t t,
                                                simd::path path = simd::path::vector) noexcept {
  using batch = simd::batch<std::uint8_t>;
  constexpr std::size_t w = batch::size;
  const batch threshold(t);
  std::size_t i = 0;
  // Four blocks per test (their maximum), then the block, then the byte.
  for (; path != simd::path::scalar && i + 4 * w <= n; i += 4 * w) {
    const batch m01 = simd::max_u8(batch::load_unaligned(p + i), batch::load_unaligned(p + i + w));
    const batch m23 =
        simd::max_u8(batch::load_unaligned(p + i + 2 * w), batch::load_unaligned(p + i + 3 * w));
    if (xsimd::any(simd::at_least_u8(simd::max_u8(m01, m23), threshold))) break;
  }
  for (; path != simd::path::scalar && i + w <= n; i += w) {
    if (xsimd::any(simd::at_least_u8(batch::load_unaligned(p + i), threshold))) break;
  }
  for (; i < n; ++i) {
    if (p[i] >= t) return i;
  }
  return n;
}

/// Calls t = f(i) for every i in [0, n), in ascending order, with p[i] >= t, where t starts
/// at `t0` and is what the last call returned (a threshold that only rises; above 255 stops).
/// Groups of four SIMD blocks are skipped by the test of their maximum; a group with a byte
/// at or above t gives one 64-bit mask whose bits are visited in order, so a found byte costs
/// one loop exit rather than a restart of the block scans.
template <class F>
void for_each_at_least_rising(const std::uint8_t* p, std::size_t n, std::uint8_t t0, F&& f,
                              simd::path path = simd::path::vector) {
  using batch = simd::batch<std::uint8_t>;
  constexpr std::size_t w = batch::size;
  int t = t0;
  batch threshold(t0);
  const auto visit = [&](std::size_t base, std::uint64_t m) {
    const int before = t;
    for (; m != 0 && t <= 255; m &= m - 1) {
      const std::size_t i = base + static_cast<std::size_t>(std::countr_zero(m));
      if (p[i] >= t) t = f(i);
    }
    if (t != before && t <= 255) threshold = batch(static_cast<std::uint8_t>(t));
  };
  const auto mask = [&](const batch& b) { return simd::bits(simd::at_least_u8(b, threshold)); };
  std::size_t i = 0;
  if constexpr (w <= 16) {
    for (; path != simd::path::scalar && i + 4 * w <= n && t <= 255; i += 4 * w) {
      const batch b0 = batch::load_unaligned(p + i);
      const batch b1 = batch::load_unaligned(p + i + w);
      const batch b2 = batch::load_unaligned(p + i + 2 * w);
      const batch b3 = batch::load_unaligned(p + i + 3 * w);
      const batch top = simd::max_u8(simd::max_u8(b0, b1), simd::max_u8(b2, b3));
      if (!xsimd::any(simd::at_least_u8(top, threshold))) continue;
      visit(i, mask(b0) | (mask(b1) << w) | (mask(b2) << (2 * w)) | (mask(b3) << (3 * w)));
    }
  }
  for (; path != simd::path::scalar && i + w <= n && t <= 255; i += w)
    visit(i, mask(batch::load_unaligned(p + i)));
  for (; i < n && t <= 255; ++i) {
    if (p[i] >= t) t = f(i);
  }
}

/// The k-th largest lane of `m` (1 <= k <= lanes): the largest, with one lane of the largest
/// set to 0 k - 1 times first (no data-dependent branch, where std::nth_element's partitions
/// miss).
[[nodiscard]] inline std::uint8_t kth_largest_lane(simd::batch<std::uint8_t> m,
                                                   std::size_t k) noexcept {
  using batch = simd::batch<std::uint8_t>;
  constexpr std::size_t w = batch::size;
  alignas(64) std::array<std::uint8_t, w> index{};
  for (std::size_t l = 0; l < w; ++l) index[l] = static_cast<std::uint8_t>(l);
  const batch lane = batch::load_aligned(index.data());
  const batch zero(std::uint8_t{0});
  for (std::size_t r = 1; r < k; ++r) {
    const std::uint64_t at = simd::bits(m == batch(simd::reduce_max_u8(m)));
    m = xsimd::select(lane == batch(static_cast<std::uint8_t>(std::countr_zero(at))), zero, m);
  }
  return simd::reduce_max_u8(m);
}

/// A lower bound of the k-th largest byte of p[0, n): the k-th largest of the per-lane
/// maxima over the whole SIMD blocks, which are k distinct bytes of p (one pass, one max per
/// block). 0 (no bound) when k is 0 or exceeds the lanes, without a whole block, or on the
/// scalar path.
[[nodiscard]] inline std::uint8_t kth_largest_lower_bound(
    const std::uint8_t* p, std::size_t n, std::size_t k,
    simd::path path = simd::path::vector) noexcept {
  using batch = simd::batch<std::uint8_t>;
  constexpr std::size_t w = batch::size;
  if (path == simd::path::scalar || k == 0 || k > w || n < w) return 0;
  batch m = batch::load_unaligned(p);
  std::size_t i = w;
  for (; i + 2 * w <= n; i += 2 * w) {
    m = simd::max_u8(m,
                     simd::max_u8(batch::load_unaligned(p + i), batch::load_unaligned(p + i + w)));
  }
  if (i + w <= n) m = simd::max_u8(m, batch::load_unaligned(p + i));
  return kth_largest_lane(m, k);
}

/// Whether more than `limit` bytes of p[0, n) are >= t: a count of one saturating subtract
/// and one sum per SIMD block, stopped once it passes `limit` (checked every four blocks).
[[nodiscard]] inline bool more_at_least_than(const std::uint8_t* p, std::size_t n, std::uint8_t t,
                                             std::size_t limit,
                                             simd::path path = simd::path::vector) noexcept {
  if (t == 0) return n > limit;
  using batch = simd::batch<std::uint8_t>;
  using sums = simd::batch<std::uint64_t>;
  constexpr std::size_t w = batch::size;
  const batch below(static_cast<std::uint8_t>(t - 1));
  const batch one(1);
  // 1 for a byte >= t, else 0: min(max(b - (t - 1), 0), 1)
  const auto passing = [&](std::size_t i) {
    return simd::min_u8(xsimd::ssub(batch::load_unaligned(p + i), below), one);
  };
  std::size_t count = 0;
  std::size_t i = 0;
  for (; path != simd::path::scalar && i + 4 * w <= n && count <= limit; i += 4 * w) {
    const sums s =
        simd::sum8_u8(passing(i) + passing(i + w) + passing(i + 2 * w) + passing(i + 3 * w));
    count += static_cast<std::size_t>(xsimd::hadd(s));
  }
  for (; i < n && count <= limit; ++i) count += p[i] >= t ? 1U : 0U;
  return count > limit;
}

/// Calls f(i) for every i in [0, n) with p[i] >= t, in ascending order: one compare and one
/// bit mask per SIMD block, then the set bits (of 64 bytes at once where the blocks are
/// narrower, so one loop over the bits ends per 64 bytes: its exit is the branch that misses).
template <class F>
void for_each_at_least(const std::uint8_t* p, std::size_t n, std::uint8_t t, F&& f,
                       simd::path path = simd::path::vector) {
  using batch = simd::batch<std::uint8_t>;
  constexpr std::size_t w = batch::size;
  const batch threshold(t);
  const auto mask = [&](std::size_t i) {
    return simd::bits(simd::at_least_u8(batch::load_unaligned(p + i), threshold));
  };
  std::size_t i = 0;
  if constexpr (w <= 16) {
    for (; path != simd::path::scalar && i + 4 * w <= n; i += 4 * w) {
      std::uint64_t m = mask(i) | (mask(i + w) << w) | (mask(i + 2 * w) << (2 * w)) |
                        (mask(i + 3 * w) << (3 * w));
      for (; m != 0; m &= m - 1) f(i + static_cast<std::size_t>(std::countr_zero(m)));
    }
  }
  for (; path != simd::path::scalar && i + w <= n; i += w) {
    std::uint64_t m = simd::bits(simd::at_least_u8(batch::load_unaligned(p + i), threshold));
    for (; m != 0; m &= m - 1) f(i + static_cast<std::size_t>(std::countr_zero(m)));
  }
  for (; i < n; ++i) {
    if (p[i] >= t) f(i);
  }
}

/// dst[i] = w[0] c[i] + sum_{k=1..mu} w[k] (c[i-k] + c[i+k]) for i in [0, n): the symmetric
/// blur of Cen 2018, taps in that order (the vector loop and the tail round alike). Blocks of
/// four batches keep their accumulators in registers across all taps; `c` must be readable
/// over [-mu, n + mu).
inline void symmetric_blur(const float* c, std::size_t n, const float* w, std::size_t mu,
                           float* dst, simd::path path = simd::path::vector) noexcept {
  using batch = simd::batch<float>;
  constexpr std::size_t bw = batch::size;
  constexpr std::size_t blk = 4 * bw;
  std::size_t i = 0;
  for (; path != simd::path::scalar && i + blk <= n; i += blk) {
    const float* p = c + i;
    const batch w0(w[0]);
    batch a0 = w0 * batch::load_unaligned(p);
    batch a1 = w0 * batch::load_unaligned(p + bw);
    batch a2 = w0 * batch::load_unaligned(p + 2 * bw);
    batch a3 = w0 * batch::load_unaligned(p + 3 * bw);
    for (std::size_t k = 1; k <= mu; ++k) {
      const batch wk(w[k]);
      const float* lo = p - k;
      const float* hi = p + k;
      a0 += wk * (batch::load_unaligned(lo) + batch::load_unaligned(hi));
      a1 += wk * (batch::load_unaligned(lo + bw) + batch::load_unaligned(hi + bw));
      a2 += wk * (batch::load_unaligned(lo + 2 * bw) + batch::load_unaligned(hi + 2 * bw));
      a3 += wk * (batch::load_unaligned(lo + 3 * bw) + batch::load_unaligned(hi + 3 * bw));
    }
    a0.store_unaligned(dst + i);
    a1.store_unaligned(dst + i + bw);
    a2.store_unaligned(dst + i + 2 * bw);
    a3.store_unaligned(dst + i + 3 * bw);
  }
  for (; i < n; ++i) {
    const float* p = c + i;
    float v = w[0] * p[0];
    for (std::size_t k = 1; k <= mu; ++k) v += w[k] * (*(p - k) + p[k]);
    dst[i] = v;
  }
}

#if defined(__x86_64__) || defined(__i386__)
/// AVX2+FMA blur of 16 cells (same sum as symmetric_blur up to float rounding: FMA and the
/// split of the taps into two chains round differently).
__attribute__((target("avx2,fma"))) inline void blur16_avx2(const float* c, const float* w,
                                                            std::size_t mu, float* dst) noexcept {
  const __m256 w0 = _mm256_set1_ps(w[0]);
  __m256 a0 = _mm256_mul_ps(w0, _mm256_loadu_ps(c));
  __m256 a1 = _mm256_mul_ps(w0, _mm256_loadu_ps(c + 8));
  __m256 b0 = _mm256_setzero_ps();
  __m256 b1 = _mm256_setzero_ps();
  std::size_t k = 1;
  for (; k + 1 <= mu; k += 2) {  // two chains per half: FMA latency, not throughput, binds
    const __m256 wk = _mm256_set1_ps(w[k]);
    const __m256 wl = _mm256_set1_ps(w[k + 1]);
    const float* lo = c - k;
    const float* hi = c + k;
    a0 = _mm256_fmadd_ps(wk, _mm256_add_ps(_mm256_loadu_ps(lo), _mm256_loadu_ps(hi)), a0);
    a1 = _mm256_fmadd_ps(wk, _mm256_add_ps(_mm256_loadu_ps(lo + 8), _mm256_loadu_ps(hi + 8)), a1);
    b0 = _mm256_fmadd_ps(wl, _mm256_add_ps(_mm256_loadu_ps(lo - 1), _mm256_loadu_ps(hi + 1)), b0);
    b1 = _mm256_fmadd_ps(wl, _mm256_add_ps(_mm256_loadu_ps(lo + 7), _mm256_loadu_ps(hi + 9)), b1);
  }
  if (k <= mu) {
    const __m256 wk = _mm256_set1_ps(w[k]);
    a0 = _mm256_fmadd_ps(wk, _mm256_add_ps(_mm256_loadu_ps(c - k), _mm256_loadu_ps(c + k)), a0);
    a1 = _mm256_fmadd_ps(wk, _mm256_add_ps(_mm256_loadu_ps(c + 8 - k), _mm256_loadu_ps(c + 8 + k)),
                         a1);
  }
  _mm256_storeu_ps(dst, _mm256_add_ps(a0, b0));
  _mm256_storeu_ps(dst + 8, _mm256_add_ps(a1, b1));
}
#endif

/// symmetric_blur of exactly 16 cells, on AVX2+FMA when the CPU has it (path::best). Only
/// a pre-screen uses it, so the rounding may differ between machines; the error bound does not.
inline void blur16(const float* c, const float* w, std::size_t mu, float* dst,
                   simd::path path = simd::path::best) noexcept {
#if defined(__x86_64__) || defined(__i386__)
  if (path == simd::path::best && simd::cpu_has_avx2_fma()) {
    blur16_avx2(c, w, mu, dst);
    return;
  }
#endif
  symmetric_blur(c, 16, w, mu, dst, path == simd::path::scalar ? path : simd::path::vector);
}

/// Cen 2018 attenuation bound of one cell (V = float) or of a batch of cells, in float: with
/// x1 = max(q - p + margin, 0) and x2 = max(p + margin, 0), `x1 min(1, x1^2 h) + x2 min(1,
/// x2^2 h)` (h = 1 / (2 sigma_q^2)); the same expression in the same order for both.
template <class V>
[[nodiscard]] inline V attenuation_bound(const V& q, const V& p, const V& margin,
                                         const V& h) noexcept {
  const V zero(0.0F);
  const V one(1.0F);
  if constexpr (std::is_same_v<V, float>) {
    const float x1 = std::max(q - p + margin, zero);
    const float x2 = std::max(p + margin, zero);
    return x1 * std::min(one, x1 * x1 * h) + x2 * std::min(one, x2 * x2 * h);
  } else {
    const V x1 = xsimd::max(q - p + margin, zero);
    const V x2 = xsimd::max(p + margin, zero);
    return x1 * xsimd::min(one, x1 * x1 * h) + x2 * xsimd::min(one, x2 * x2 * h);
  }
}

#if defined(__x86_64__) || defined(__i386__)
/// AVX2 body of bound_mask16.
__attribute__((target("avx2"))) inline std::uint32_t bound_mask16_avx2(const float* q,
                                                                       const float* p, float margin,
                                                                       float h,
                                                                       float limit) noexcept {
  const __m256 m = _mm256_set1_ps(margin);
  const __m256 hh = _mm256_set1_ps(h);
  const __m256 one = _mm256_set1_ps(1.0F);
  const __m256 zero = _mm256_setzero_ps();
  const __m256 lim = _mm256_set1_ps(limit);
  std::uint32_t mask = 0;
  for (std::size_t t = 0; t < 16; t += 8) {
    const __m256 qv = _mm256_loadu_ps(q + t);
    const __m256 pv = _mm256_loadu_ps(p + t);
    const __m256 x1 = _mm256_max_ps(_mm256_add_ps(_mm256_sub_ps(qv, pv), m), zero);
    const __m256 x2 = _mm256_max_ps(_mm256_add_ps(pv, m), zero);
    const __m256 f1 =
        _mm256_mul_ps(x1, _mm256_min_ps(one, _mm256_mul_ps(_mm256_mul_ps(x1, x1), hh)));
    const __m256 f2 =
        _mm256_mul_ps(x2, _mm256_min_ps(one, _mm256_mul_ps(_mm256_mul_ps(x2, x2), hh)));
    const __m256 gt = _mm256_cmp_ps(_mm256_add_ps(f1, f2), lim, _CMP_GT_OQ);
    mask |= static_cast<std::uint32_t>(_mm256_movemask_ps(gt)) << t;
  }
  return mask;
}
#endif

/// Bit t of the result (t < 16) is set when attenuation_bound(q[t], p[t], ...) > limit.
[[nodiscard]] inline std::uint32_t bound_mask16(const float* q, const float* p, float margin,
                                                float h, float limit,
                                                simd::path path = simd::path::best) noexcept {
#if defined(__x86_64__) || defined(__i386__)
  if (path == simd::path::best && simd::cpu_has_avx2_fma())
    return bound_mask16_avx2(q, p, margin, h, limit);
#endif
  using batch = simd::batch<float>;
  constexpr std::size_t bw = batch::size;
  static_assert(16 % bw == 0 || bw > 16);
  std::uint64_t mask = 0;
  if (path != simd::path::scalar && bw <= 16) {
    const batch m(margin);
    const batch hh(h);
    const batch lim(limit);
    for (std::size_t t = 0; t < 16; t += bw) {
      const batch b =
          attenuation_bound(batch::load_unaligned(q + t), batch::load_unaligned(p + t), m, hh);
      mask |= simd::bits(b > lim) << t;
    }
  } else {
    for (std::size_t t = 0; t < 16; ++t)
      if (attenuation_bound(q[t], p[t], margin, h) > limit) mask |= std::uint64_t{1} << t;
  }
  return static_cast<std::uint32_t>(mask);
}

/// One box of the Cen 2018 band screen in fixed point: the box `[i - radius, i + radius]` is the
/// union of two ladder windows of length 2^level, the second `shift` cells after the first.
struct fixed_band {
  const std::uint8_t* hi;  ///< sliding maxima of length 2^level (the row itself for level 0)
  const std::uint8_t* lo;  ///< sliding minima
  std::size_t radius;
  std::size_t shift;
  std::uint16_t weight;  ///< ceil(band mass * 65536)
};

/// Scalar fixed-point screen value of one cell (the SIMD kernel computes the same sums).
inline void fixed_band_sums(const std::uint8_t* v, std::size_t i,
                            const std::vector<fixed_band>& bands, std::uint32_t& upper,
                            std::uint32_t& spread) noexcept {
  // floor((x << 8) * weight / 65536) per term, as simd::mulhi_u16 rounds.
  const auto term = [](unsigned x, std::uint16_t w) { return ((x << 8) * w) >> 16; };
  upper = term(v[i], bands[0].weight);
  spread = 0;
  for (std::size_t k = 1; k < bands.size(); ++k) {
    const fixed_band& b = bands[k];
    const std::size_t x = i - b.radius;
    const unsigned mx = std::max(b.hi[x], b.hi[x + b.shift]);
    const unsigned mn = std::min(b.lo[x], b.lo[x + b.shift]);
    upper += term(mx, b.weight);
    spread += term(static_cast<unsigned>(v[i]) - mn, b.weight);
  }
}

#if defined(__x86_64__) || defined(__i386__)
/// AVX2 body of fixed_band_screen: 32 cells per step from `i`; returns where it stopped.
__attribute__((target("avx2"))) inline std::size_t fixed_band_screen_avx2(
    const std::uint8_t* v, std::size_t i, std::size_t last, const std::vector<fixed_band>& bands,
    std::uint16_t upper_limit, std::uint16_t spread_limit, std::vector<std::uint32_t>& out) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i lu = _mm256_set1_epi16(static_cast<short>(upper_limit));
  const __m256i ls = _mm256_set1_epi16(static_cast<short>(spread_limit));
  const __m256i w0 = _mm256_set1_epi16(static_cast<short>(bands[0].weight));
  for (; i + 32 <= last; i += 32) {
    const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(v + i));
    // In-lane unpacks: a0 holds cells 0-7 and 16-23, a1 cells 8-15 and 24-31; the in-lane
    // pack at the end restores cell order.
    __m256i a0 = _mm256_mulhi_epu16(_mm256_unpacklo_epi8(zero, vi), w0);
    __m256i a1 = _mm256_mulhi_epu16(_mm256_unpackhi_epi8(zero, vi), w0);
    __m256i s0 = zero;
    __m256i s1 = zero;
    for (std::size_t k = 1; k < bands.size(); ++k) {
      const fixed_band& b = bands[k];
      const std::size_t x = i - b.radius;
      const __m256i mx =
          _mm256_max_epu8(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(b.hi + x)),
                          _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b.hi + x + b.shift)));
      const __m256i mn =
          _mm256_min_epu8(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(b.lo + x)),
                          _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b.lo + x + b.shift)));
      const __m256i d = _mm256_subs_epu8(vi, mn);
      const __m256i wk = _mm256_set1_epi16(static_cast<short>(b.weight));
      a0 = _mm256_add_epi16(a0, _mm256_mulhi_epu16(_mm256_unpacklo_epi8(zero, mx), wk));
      a1 = _mm256_add_epi16(a1, _mm256_mulhi_epu16(_mm256_unpackhi_epi8(zero, mx), wk));
      s0 = _mm256_add_epi16(s0, _mm256_mulhi_epu16(_mm256_unpacklo_epi8(zero, d), wk));
      s1 = _mm256_add_epi16(s1, _mm256_mulhi_epu16(_mm256_unpackhi_epi8(zero, d), wk));
    }
    const __m256i x0 = _mm256_or_si256(_mm256_subs_epu16(a0, lu), _mm256_subs_epu16(s0, ls));
    const __m256i x1 = _mm256_or_si256(_mm256_subs_epu16(a1, lu), _mm256_subs_epu16(s1, ls));
    const __m256i ok =
        _mm256_packs_epi16(_mm256_cmpeq_epi16(x0, zero), _mm256_cmpeq_epi16(x1, zero));
    auto cand = ~static_cast<std::uint32_t>(_mm256_movemask_epi8(ok));
    while (cand != 0) {
      out.push_back(
          static_cast<std::uint32_t>(i + static_cast<std::size_t>(std::countr_zero(cand))));
      cand &= cand - 1;
    }
  }
  return i;
}
#endif

/// Cen 2018 band screen of the 8-bit cells [first, last) of `v`: appends (ascending) each cell i
/// whose fixed-point sums exceed a limit, `upper(i) > upper_limit` or `spread(i) >
/// spread_limit`, where upper = sum_k floor(256 w_k max_k) and spread = sum_{k>=1} floor(256 w_k
/// (v_i - min_k)) (units of 1/256 sample). Both sums stay below 65536 for weights summing to
/// about 1, so 16-bit lanes never overflow.
inline void fixed_band_screen(const std::uint8_t* v, std::size_t first, std::size_t last,
                              const std::vector<fixed_band>& bands, std::uint32_t upper_limit,
                              std::uint32_t spread_limit, std::vector<std::uint32_t>& out,
                              simd::path path = simd::path::best) {
  using bytes = simd::batch<std::uint8_t>;
  using words = simd::batch<std::uint16_t>;
  constexpr std::size_t bw = bytes::size;
  std::size_t i = first;
  const auto lu16 = static_cast<std::uint16_t>(std::min<std::uint32_t>(upper_limit, 65535));
  const auto ls16 = static_cast<std::uint16_t>(std::min<std::uint32_t>(spread_limit, 65535));
#if defined(__x86_64__) || defined(__i386__)
  if (path == simd::path::best && simd::cpu_has_avx2_fma())
    i = fixed_band_screen_avx2(v, i, last, bands, lu16, ls16, out);
#endif
  if (path != simd::path::scalar) {
    const words lu(lu16);
    const words ls(ls16);
    const words zero(std::uint16_t{0});
    const words w0(bands[0].weight);
    // (x << 8) * w / 65536 per term, as fixed_band_sums
    const auto term = [](const words& x, const words& w) { return simd::mulhi_u16(x << 8, w); };
    for (; i + bw <= last; i += bw) {
      const bytes vi = bytes::load_unaligned(v + i);
      words a0 = term(simd::widen<false>(vi), w0);
      words a1 = term(simd::widen<true>(vi), w0);
      words s0 = zero;
      words s1 = zero;
      for (std::size_t k = 1; k < bands.size(); ++k) {
        const fixed_band& b = bands[k];
        const std::size_t x = i - b.radius;
        const bytes mx = simd::max_u8(bytes::load_unaligned(b.hi + x),
                                      bytes::load_unaligned(b.hi + x + b.shift));
        const bytes mn = simd::min_u8(bytes::load_unaligned(b.lo + x),
                                      bytes::load_unaligned(b.lo + x + b.shift));
        const bytes d = xsimd::ssub(vi, mn);
        const words wk(b.weight);
        a0 += term(simd::widen<false>(mx), wk);
        a1 += term(simd::widen<true>(mx), wk);
        s0 += term(simd::widen<false>(d), wk);
        s1 += term(simd::widen<true>(d), wk);
      }
      // Excluded lanes: both sums at or below their limits (saturating differences 0).
      const auto ok0 = (xsimd::ssub(a0, lu) | xsimd::ssub(s0, ls)) == zero;
      const auto ok1 = (xsimd::ssub(a1, lu) | xsimd::ssub(s1, ls)) == zero;
      std::uint64_t cand = ~simd::bits_of_halves(ok0, ok1);
      if constexpr (bw < 64) cand &= (std::uint64_t{1} << bw) - 1;
      for (; cand != 0; cand &= cand - 1)
        out.push_back(
            static_cast<std::uint32_t>(i + static_cast<std::size_t>(std::countr_zero(cand))));
    }
  }
  for (; i < last; ++i) {
    std::uint32_t up = 0;
    std::uint32_t sp = 0;
    fixed_band_sums(v, i, bands, up, sp);
    if (up > upper_limit || sp > spread_limit) out.push_back(static_cast<std::uint32_t>(i));
  }
}

#if defined(__x86_64__) || defined(__i386__)
/// AVX2 body of extrema_step from `x`; returns where it stopped.
__attribute__((target("avx2"))) inline std::size_t extrema_step_avx2(
    const std::uint8_t* ph, const std::uint8_t* pl, std::size_t half, std::size_t x,
    std::size_t count, std::uint8_t* h, std::uint8_t* l) noexcept {
  // No lambdas here: they would not inherit the target attribute.
  for (; x + 32 <= count; x += 32) {
    const __m256i h0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ph + x));
    const __m256i h1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ph + x + half));
    const __m256i l0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(pl + x));
    const __m256i l1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(pl + x + half));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(h + x), _mm256_max_epu8(h0, h1));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(l + x), _mm256_min_epu8(l0, l1));
  }
  return x;
}
#endif

/// Sliding maxima and minima ladder step over bytes: h[x] = max(ph[x], ph[x + half]),
/// l[x] = min(pl[x], pl[x + half]) for x < count.
inline void extrema_step(const std::uint8_t* ph, const std::uint8_t* pl, std::size_t half,
                         std::size_t count, std::uint8_t* h, std::uint8_t* l,
                         simd::path path = simd::path::best) noexcept {
  using bytes = simd::batch<std::uint8_t>;
  constexpr std::size_t bw = bytes::size;
  std::size_t x = 0;
#if defined(__x86_64__) || defined(__i386__)
  if (path == simd::path::best && simd::cpu_has_avx2_fma())
    x = extrema_step_avx2(ph, pl, half, x, count, h, l);
#endif
  for (; path != simd::path::scalar && x + bw <= count; x += bw) {
    simd::max_u8(bytes::load_unaligned(ph + x), bytes::load_unaligned(ph + x + half))
        .store_unaligned(h + x);
    simd::min_u8(bytes::load_unaligned(pl + x), bytes::load_unaligned(pl + x + half))
        .store_unaligned(l + x);
  }
  for (; x < count; ++x) {
    h[x] = std::max(ph[x], ph[x + half]);
    l[x] = std::min(pl[x], pl[x + half]);
  }
}

/// Exact sum of the bytes p[0, n).
[[nodiscard]] inline std::uint64_t byte_sum(const std::uint8_t* p, std::size_t n,
                                            simd::path path = simd::path::vector) noexcept {
  using bytes = simd::batch<std::uint8_t>;
  using sums = simd::batch<std::uint64_t>;
  constexpr std::size_t bw = bytes::size;
  sums acc(std::uint64_t{0});
  std::size_t i = 0;
  for (; path != simd::path::scalar && i + bw <= n; i += bw)
    acc += simd::sum8_u8(bytes::load_unaligned(p + i));
  std::uint64_t sum = simd::reduce_sum_u64(acc);
  for (; i < n; ++i) sum += p[i];
  return sum;
}

/// Exact moments of the bytes of p[0, n) at or below `c`, through d = c - b >= 0.
struct byte_moments {
  std::uint64_t count = 0;   ///< bytes b <= c
  std::uint64_t sum = 0;     ///< sum of d
  std::uint64_t sum_sq = 0;  ///< sum of d^2
};

/// byte_moments of p[0, n) below or at `c`.
[[nodiscard]] inline byte_moments moments_at_or_below(
    const std::uint8_t* p, std::size_t n, std::uint8_t c,
    simd::path path = simd::path::vector) noexcept {
  using bytes = simd::batch<std::uint8_t>;
  using words = simd::batch<std::uint16_t>;
  using sums = simd::batch<std::uint64_t>;
  using squares = simd::batch<std::uint32_t>;
  constexpr std::size_t bw = bytes::size;
  byte_moments m;
  std::size_t i = 0;
  const bytes cv(c);
  const bytes one(std::uint8_t{1});
  const bytes zero(std::uint8_t{0});
  while (path != simd::path::scalar && i + bw <= n) {
    sums cnt(std::uint64_t{0});
    sums sum(std::uint64_t{0});
    squares sq(std::uint32_t{0});  // at most 4 * 255^2 per lane and step: flushed every 4096
    for (std::size_t steps = 0; steps < 4096 && i + bw <= n; ++steps, i += bw) {
      const bytes b = bytes::load_unaligned(p + i);
      const bytes d = xsimd::ssub(cv, b);  // 0 above c
      cnt += simd::sum8_u8(xsimd::select(simd::at_least_u8(cv, b), one, zero));
      sum += simd::sum8_u8(d);
      const words dl = simd::widen<false>(d);
      const words dh = simd::widen<true>(d);
      const words ql = dl * dl;  // d^2 <= 65025 fits 16 bits
      const words qh = dh * dh;
      sq += simd::widen<false>(ql) + simd::widen<true>(ql) + simd::widen<false>(qh) +
            simd::widen<true>(qh);
    }
    m.count += simd::reduce_sum_u64(cnt);
    m.sum += simd::reduce_sum_u64(sum);
    alignas(64) std::uint32_t lanes[squares::size];
    sq.store_aligned(lanes);
    for (const std::uint32_t v : lanes) m.sum_sq += v;
  }
  for (; i < n; ++i) {
    if (p[i] <= c) {
      const std::uint64_t d = c - p[i];
      ++m.count;
      m.sum += d;
      m.sum_sq += d * d;
    }
  }
  return m;
}

/// out[i] = float(p[i]) * scale + offset for i in [0, n) (one rounding after the exact product
/// for scale 0.5).
inline void bytes_affine(const std::uint8_t* p, std::size_t n, float scale, float offset,
                         float* out, simd::path path = simd::path::vector) noexcept {
  using bytes = simd::batch<std::uint8_t>;
  using words = simd::batch<std::uint16_t>;
  using floats = simd::batch<float>;
  constexpr std::size_t bw = bytes::size;
  constexpr std::size_t fw = floats::size;
  const floats sc(scale);
  const floats of(offset);
  const auto put = [&](const simd::batch<std::uint32_t>& w32, std::size_t at) {
    const floats f = xsimd::to_float(xsimd::bitwise_cast<simd::batch<std::int32_t>>(w32));
    (f * sc + of).store_unaligned(out + at);
  };
  std::size_t i = 0;
  for (; path != simd::path::scalar && i + bw <= n; i += bw) {
    const bytes b = bytes::load_unaligned(p + i);
    const words lo = simd::widen<false>(b);
    const words hi = simd::widen<true>(b);
    put(simd::widen<false>(lo), i);
    put(simd::widen<true>(lo), i + fw);
    put(simd::widen<false>(hi), i + 2 * fw);
    put(simd::widen<true>(hi), i + 3 * fw);
  }
  for (; i < n; ++i) out[i] = static_cast<float>(p[i]) * scale + offset;
}

}  // namespace radar_extract::extractors::detail
