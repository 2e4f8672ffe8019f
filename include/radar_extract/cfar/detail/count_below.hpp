// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace radar_extract::cfar::detail {

/// Number of bytes below `level` in [p, p + n), level in [0, 256] (256: every byte). The
/// byte-row kernel of the IS exact counts and the OS/TM rank cursor and block screen. SSE2:
/// sixteen bytes per step; the last partial step reloads the final sixteen bytes and masks
/// off those already counted, so no byte outside the range is read.
[[nodiscard]] inline std::size_t count_below(const std::uint8_t* p, std::size_t n,
                                             std::size_t level) noexcept {
  if (level == 0) return 0;
  if (level > 255) return n;
#if defined(__SSE2__)
  if (n >= 16) {
    // counts x <= top = level - 1
    const __m128i top = _mm_set1_epi8(static_cast<char>(level - 1));
    const __m128i zero = _mm_setzero_si128();
    std::size_t total = 0;
    std::size_t i = 0;
    while (i + 16 <= n) {
      __m128i acc = zero;  // per-lane counts, at most 255 steps before folding
      const std::size_t stop = std::min(n - n % 16, i + 16 * 255);
      for (; i < stop; i += 16) {
        const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i));
        acc = _mm_sub_epi8(acc, _mm_cmpeq_epi8(_mm_min_epu8(x, top), x));
      }
      const __m128i s = _mm_sad_epu8(acc, zero);
      total += static_cast<std::size_t>(_mm_cvtsi128_si32(s)) +
               static_cast<std::size_t>(_mm_cvtsi128_si32(_mm_srli_si128(s, 8)));
    }
    if (const std::size_t rem = n - i; rem > 0) {
      alignas(16) static constexpr std::uint8_t tail_mask[32] = {
          0,    0,    0,    0,    0,    0,    0,    0,    0,    0,    0,
          0,    0,    0,    0,    0,    0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
          0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
      const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + n - 16));
      const __m128i m = _mm_loadu_si128(reinterpret_cast<const __m128i*>(tail_mask + rem));
      const __m128i hit = _mm_and_si128(_mm_cmpeq_epi8(_mm_min_epu8(x, top), x), m);
      const __m128i s = _mm_sad_epu8(_mm_sub_epi8(zero, hit), zero);
      total += static_cast<std::size_t>(_mm_cvtsi128_si32(s)) +
               static_cast<std::size_t>(_mm_cvtsi128_si32(_mm_srli_si128(s, 8)));
    }
    return total;
  }
#endif
  std::size_t total = 0;
  for (std::size_t i = 0; i < n; ++i) total += p[i] < level ? 1U : 0U;
  return total;
}

}  // namespace radar_extract::cfar::detail
