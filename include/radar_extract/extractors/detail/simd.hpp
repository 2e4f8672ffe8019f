// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The only place the extractors layer touches xsimd (Debian's 8.1 API).
#include <cstddef>
#include <cstdint>

#include <xsimd/xsimd.hpp>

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

}  // namespace radar_extract::extractors::detail
