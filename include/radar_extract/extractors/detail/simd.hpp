// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The only place the extractors layer touches xsimd (Debian's 8.1 API) or intrinsics.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <xsimd/xsimd.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace radar_extract::extractors::detail {

/// Index of the first byte of p[0, n) that is >= t, or n. Skips whole SIMD blocks of weak
/// bins, which is most of a radar row.
[[nodiscard]] inline std::size_t first_at_least(const std::uint8_t* p, std::size_t n,
                                                std::uint8_t t) noexcept {
  using batch = xsimd::batch<std::uint8_t>;
  constexpr std::size_t w = batch::size;
  const batch threshold(t);
  std::size_t i = 0;
  for (; i + w <= n; i += w) {
    if (xsimd::any(batch::load_unaligned(p + i) >= threshold)) break;
  }
  for (; i < n; ++i) {
    if (p[i] >= t) return i;
  }
  return n;
}

/// dst[i] = w[0] c[i] + sum_{k=1..mu} w[k] (c[i-k] + c[i+k]) for i in [0, n): the symmetric
/// blur of Cen 2018, taps in that order. Blocks of four batches keep their accumulators in
/// registers across all taps; `c` must be readable over [-mu, n + mu).
inline void symmetric_blur(const float* c, std::size_t n, const float* w, std::size_t mu,
                           float* dst) noexcept {
  using batch = xsimd::batch<float>;
  constexpr std::size_t bw = batch::size;
  constexpr std::size_t blk = 4 * bw;
  std::size_t i = 0;
  for (; i + blk <= n; i += blk) {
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
  // floor((x << 8) * weight / 65536) per term, as _mm_mulhi_epu16 rounds.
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

/// Cen 2018 band screen of the 8-bit cells [first, last) of `v`: appends (ascending) each cell i
/// whose fixed-point sums exceed a limit, `upper(i) > upper_limit` or `spread(i) >
/// spread_limit`, where upper = sum_k floor(256 w_k max_k) and spread = sum_{k>=1} floor(256 w_k
/// (v_i - min_k)) (units of 1/256 sample). Both sums stay below 65536 for weights summing to
/// about 1, so 16-bit lanes never overflow.
inline void fixed_band_screen(const std::uint8_t* v, std::size_t first, std::size_t last,
                              const std::vector<fixed_band>& bands, std::uint32_t upper_limit,
                              std::uint32_t spread_limit, std::vector<std::uint32_t>& out) {
  std::size_t i = first;
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  const auto lu = _mm_set1_epi16(static_cast<short>(std::min<std::uint32_t>(upper_limit, 65535)));
  const auto ls = _mm_set1_epi16(static_cast<short>(std::min<std::uint32_t>(spread_limit, 65535)));
  const auto load = [](const std::uint8_t* p) {
    return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  };
  const auto w0 = _mm_set1_epi16(static_cast<short>(bands[0].weight));
  for (; i + 16 <= last; i += 16) {
    const __m128i vi = load(v + i);
    __m128i a0 = _mm_mulhi_epu16(_mm_unpacklo_epi8(zero, vi), w0);
    __m128i a1 = _mm_mulhi_epu16(_mm_unpackhi_epi8(zero, vi), w0);
    __m128i s0 = zero;
    __m128i s1 = zero;
    for (std::size_t k = 1; k < bands.size(); ++k) {
      const fixed_band& b = bands[k];
      const std::size_t x = i - b.radius;
      const __m128i mx = _mm_max_epu8(load(b.hi + x), load(b.hi + x + b.shift));
      const __m128i d = _mm_subs_epu8(vi, _mm_min_epu8(load(b.lo + x), load(b.lo + x + b.shift)));
      const auto wk = _mm_set1_epi16(static_cast<short>(b.weight));
      a0 = _mm_add_epi16(a0, _mm_mulhi_epu16(_mm_unpacklo_epi8(zero, mx), wk));
      a1 = _mm_add_epi16(a1, _mm_mulhi_epu16(_mm_unpackhi_epi8(zero, mx), wk));
      s0 = _mm_add_epi16(s0, _mm_mulhi_epu16(_mm_unpacklo_epi8(zero, d), wk));
      s1 = _mm_add_epi16(s1, _mm_mulhi_epu16(_mm_unpackhi_epi8(zero, d), wk));
    }
    // Excluded lanes: both sums at or below their limits (unsigned: saturating difference 0).
    const __m128i x0 = _mm_or_si128(_mm_subs_epu16(a0, lu), _mm_subs_epu16(s0, ls));
    const __m128i x1 = _mm_or_si128(_mm_subs_epu16(a1, lu), _mm_subs_epu16(s1, ls));
    const __m128i ok = _mm_packs_epi16(_mm_cmpeq_epi16(x0, zero), _mm_cmpeq_epi16(x1, zero));
    auto cand = ~static_cast<unsigned>(_mm_movemask_epi8(ok)) & 0xFFFFU;
    while (cand != 0) {
      out.push_back(
          static_cast<std::uint32_t>(i + static_cast<std::size_t>(std::countr_zero(cand))));
      cand &= cand - 1;
    }
  }
#endif
  for (; i < last; ++i) {
    std::uint32_t up = 0;
    std::uint32_t sp = 0;
    fixed_band_sums(v, i, bands, up, sp);
    if (up > upper_limit || sp > spread_limit) out.push_back(static_cast<std::uint32_t>(i));
  }
}

/// Sliding maxima and minima ladder step over bytes: h[x] = max(ph[x], ph[x + half]),
/// l[x] = min(pl[x], pl[x + half]) for x < count.
inline void extrema_step(const std::uint8_t* ph, const std::uint8_t* pl, std::size_t half,
                         std::size_t count, std::uint8_t* h, std::uint8_t* l) noexcept {
  std::size_t x = 0;
#if defined(__SSE2__)
  const auto load = [](const std::uint8_t* p) {
    return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  };
  for (; x + 16 <= count; x += 16) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(h + x),
                     _mm_max_epu8(load(ph + x), load(ph + x + half)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(l + x),
                     _mm_min_epu8(load(pl + x), load(pl + x + half)));
  }
#endif
  for (; x < count; ++x) {
    h[x] = std::max(ph[x], ph[x + half]);
    l[x] = std::min(pl[x], pl[x + half]);
  }
}

/// Exact sum of the bytes p[0, n).
[[nodiscard]] inline std::uint64_t byte_sum(const std::uint8_t* p, std::size_t n) noexcept {
  std::uint64_t sum = 0;
  std::size_t i = 0;
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  __m128i acc = zero;
  for (; i + 16 <= n; i += 16)
    acc = _mm_add_epi64(
        acc, _mm_sad_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i)), zero));
  alignas(16) std::uint64_t lanes[2];
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes), acc);
  sum = lanes[0] + lanes[1];
#endif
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
[[nodiscard]] inline byte_moments moments_at_or_below(const std::uint8_t* p, std::size_t n,
                                                      std::uint8_t c) noexcept {
  byte_moments m;
  std::size_t i = 0;
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  const __m128i one = _mm_set1_epi8(1);
  const __m128i cv = _mm_set1_epi8(static_cast<char>(c));
  while (i + 16 <= n) {
    __m128i cnt = zero;
    __m128i sum = zero;
    __m128i sq = zero;  // 32-bit lanes: at most 2 * 2 * 255^2 per step, flushed every 4096 steps
    for (std::size_t steps = 0; steps < 4096 && i + 16 <= n; ++steps, i += 16) {
      const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i));
      const __m128i in = _mm_cmpeq_epi8(_mm_min_epu8(b, cv), b);
      const __m128i d = _mm_subs_epu8(cv, b);
      cnt = _mm_add_epi64(cnt, _mm_sad_epu8(_mm_and_si128(in, one), zero));
      sum = _mm_add_epi64(sum, _mm_sad_epu8(d, zero));
      const __m128i dl = _mm_unpacklo_epi8(d, zero);
      const __m128i dh = _mm_unpackhi_epi8(d, zero);
      sq = _mm_add_epi32(sq, _mm_add_epi32(_mm_madd_epi16(dl, dl), _mm_madd_epi16(dh, dh)));
    }
    alignas(16) std::uint64_t l64[2];
    alignas(16) std::uint32_t l32[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(l64), cnt);
    m.count += l64[0] + l64[1];
    _mm_store_si128(reinterpret_cast<__m128i*>(l64), sum);
    m.sum += l64[0] + l64[1];
    _mm_store_si128(reinterpret_cast<__m128i*>(l32), sq);
    m.sum_sq += std::uint64_t{l32[0]} + l32[1] + l32[2] + l32[3];
  }
#endif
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
                         float* out) noexcept {
  std::size_t i = 0;
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  const __m128 sc = _mm_set1_ps(scale);
  const __m128 of = _mm_set1_ps(offset);
  for (; i + 16 <= n; i += 16) {
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i));
    const __m128i lo = _mm_unpacklo_epi8(b, zero);
    const __m128i hi = _mm_unpackhi_epi8(b, zero);
    const auto put = [&](__m128i w32, std::size_t at) {
      _mm_storeu_ps(out + at, _mm_add_ps(_mm_mul_ps(_mm_cvtepi32_ps(w32), sc), of));
    };
    put(_mm_unpacklo_epi16(lo, zero), i);
    put(_mm_unpackhi_epi16(lo, zero), i + 4);
    put(_mm_unpacklo_epi16(hi, zero), i + 8);
    put(_mm_unpackhi_epi16(hi, zero), i + 12);
  }
#endif
  for (; i < n; ++i) out[i] = static_cast<float>(p[i]) * scale + offset;
}

}  // namespace radar_extract::extractors::detail
