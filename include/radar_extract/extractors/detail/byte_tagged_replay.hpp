// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include <radar_extract/cfar/range_gate.hpp>
#include <radar_extract/detail/simd/cpu.hpp>
#include <radar_extract/extractors/detail/sorted_prefix.hpp>
#include <radar_extract/extractors/detail/top_k.hpp>

namespace radar_extract::extractors::detail {

/// The most passing bins the tagged replay takes: a tag is the bin's index in the passing list,
/// one byte (the 11 Oxford scans' F1 rows: 12 of 1561 replayed rows have more).
inline constexpr std::size_t tagged_limit = 256;

/// A tagged element: its byte in the high half (the only part compared), its tag in the low.
using tagged = std::uint16_t;

/// libstdc++'s order of the authors' sort on tagged elements: value descending, tags ignored.
inline bool tagged_greater(tagged a, tagged b) noexcept { return (a >> 8) > (b >> 8); }

/// Reused buffers of authors_tagged_top_k_row.
struct tagged_replay_scratch {
  std::vector<std::uint8_t> bytes;   ///< the passing bytes in bin order (64 bytes of slack)
  std::vector<std::uint64_t> masks;  ///< which bytes of each 64-byte word of the gate pass
  std::vector<tagged> elements;      ///< value << 8 | index in the passing list (+ 64)
  std::vector<std::uint16_t> up;     ///< a partition's stops of the scan up, ascending
  std::vector<std::uint16_t> down;   ///< those of the scan down, ascending
  std::vector<std::uint16_t> kept;   ///< the kept tags, then those ranked
};

#if defined(__x86_64__) || defined(__i386__)
#define RADAR_EXTRACT_VBMI2_TARGET \
  __attribute__((target("avx512f,avx512bw,avx512vbmi,avx512vbmi2,bmi,bmi2,popcnt")))

/// introsort_median's choice among first[1], first[m / 2], first[m - 1] on tagged elements,
/// as selects instead of branches (the outcomes are data: a branch missed about half the time).
inline tagged* tagged_median(tagged* first, std::size_t m) noexcept {
  const std::size_t a = 1;
  const std::size_t b = m / 2;
  const std::size_t c = m - 1;
  const bool ab = tagged_greater(first[a], first[b]);
  const bool bc = tagged_greater(first[b], first[c]);
  const bool ac = tagged_greater(first[a], first[c]);
  const std::size_t if_ab = bc ? b : (ac ? c : a);
  const std::size_t if_not = ac ? a : (bc ? c : b);
  return first + (ab ? if_ab : if_not);
}

/// @brief tagged_partition_vbmi2 for a part of 17..64 elements (the introsort's; 64 elements
/// readable and writable from `first`), without a branch on the data: the positions of both
/// scans' stops are compressed out of one register of byte positions, the number of swaps s
/// is how many i have the i-th stop up before the i-th stop down from the top (one compare),
/// and the swaps are one permutation of the part's two registers: the first s stops up take
/// the top s stops down in reverse and those take the first s stops up in reverse (two byte
/// expands into the identity). The median's swap to the front is folded into the stops' masks
/// and that permutation, so no element is stored before the registers are loaded.
RADAR_EXTRACT_VBMI2_TARGET inline tagged* tagged_partition64_vbmi2(tagged* first,
                                                                   std::size_t m) noexcept {
  // the median's swap to the front is not stored: the masks and the permutation account for it
  const auto median = static_cast<std::size_t>(tagged_median(first, m) - first);  // >= 1
  const unsigned p = first[median] >> 8U;
  const unsigned front = first[0] >> 8U;
  const std::uint64_t median_bit = std::uint64_t{1} << median;
  const __m512i at_most = _mm512_set1_epi16(static_cast<short>(p << 8U | 0xFFU));
  const __m512i at_least = _mm512_set1_epi16(static_cast<short>(p << 8U));
  const std::uint64_t inside = _bzhi_u64(~std::uint64_t{0}, static_cast<unsigned>(m));
  const auto low = static_cast<__mmask32>(inside);
  const auto high = static_cast<__mmask32>(inside >> 32U);
  // whole registers: the elements past the part (a later part's, or slack) are permuted onto
  // themselves and stored back unchanged
  const __m512i x0 = _mm512_loadu_si512(first);
  const __m512i x1 = _mm512_loadu_si512(first + 32);
  // the stops of the part as if swapped: the pivot at 0 (a stop down; the scan up starts after
  // it), the front's value at the median's place
  const std::uint64_t up =
      ((std::uint64_t{_mm512_mask_cmple_epu16_mask(low, x0, at_most)} |
        std::uint64_t{_mm512_mask_cmple_epu16_mask(high, x1, at_most)} << 32U) &
       ~(std::uint64_t{1} | median_bit)) |
      (front <= p ? median_bit : 0);
  const std::uint64_t down =
      ((std::uint64_t{_mm512_mask_cmpge_epu16_mask(low, x0, at_least)} |
        std::uint64_t{_mm512_mask_cmpge_epu16_mask(high, x1, at_least)} << 32U) &
       ~median_bit) |
      std::uint64_t{1} | (front >= p ? median_bit : 0);
  const auto ups = static_cast<unsigned>(std::popcount(up));
  const auto downs = static_cast<unsigned>(std::popcount(down));  // >= 1: the pivot
  const __m512i identity = _mm512_set_epi8(
      63, 62, 61, 60, 59, 58, 57, 56, 55, 54, 53, 52, 51, 50, 49, 48, 47, 46, 45, 44, 43, 42, 41,
      40, 39, 38, 37, 36, 35, 34, 33, 32, 31, 30, 29, 28, 27, 26, 25, 24, 23, 22, 21, 20, 19, 18,
      17, 16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  // where each place of the swapped part reads from in the part as it is: 0 and the median
  // exchanged; the stops' sources come from it, their positions (compared) from the identity
  const __mmask64 ends = __mmask64{1} | static_cast<__mmask64>(median_bit);
  const __m512i source =
      _mm512_mask_mov_epi8(identity, ends,
                           _mm512_mask_mov_epi8(_mm512_setzero_si512(), __mmask64{1},
                                                _mm512_set1_epi8(static_cast<char>(median))));
  const __m512i up_at = _mm512_maskz_compress_epi8(up, identity);  // ascending
  const __m512i down_at = _mm512_maskz_compress_epi8(down, identity);
  const __m512i up_source = _mm512_maskz_compress_epi8(up, source);
  const __m512i down_source = _mm512_maskz_compress_epi8(down, source);
  // the stops down from the top: lane i holds the (i + 1)-th highest
  const __m512i from_top =
      _mm512_sub_epi8(_mm512_set1_epi8(static_cast<char>(downs - 1)), identity);
  const __m512i down_from_top = _mm512_maskz_permutexvar_epi8(~__mmask64{0}, from_top, down_at);
  const __m512i down_source_from_top =
      _mm512_maskz_permutexvar_epi8(~__mmask64{0}, from_top, down_source);
  const std::uint64_t pairs = _bzhi_u64(~std::uint64_t{0}, std::min(ups, downs));
  const std::uint64_t before = _mm512_mask_cmplt_epu8_mask(pairs, up_at, down_from_top);
  const auto swaps = static_cast<unsigned>(std::popcount(before));  // a prefix of the pairs
  const std::uint64_t up_swapped = _pdep_u64(_bzhi_u64(~std::uint64_t{0}, swaps), up);
  const std::uint64_t down_swapped =
      down & ~_pdep_u64(_bzhi_u64(~std::uint64_t{0}, downs - swaps), down);
  const __m512i up_source_reversed = _mm512_maskz_permutexvar_epi8(
      ~__mmask64{0}, _mm512_sub_epi8(_mm512_set1_epi8(static_cast<char>(swaps - 1)), identity),
      up_source);
  // the two expands apart (neither waits for the other), then merged
  const __m512i to_up = _mm512_maskz_expand_epi8(up_swapped, down_source_from_top);
  const __m512i to_down = _mm512_maskz_expand_epi8(down_swapped, up_source_reversed);
  const __m512i from =
      _mm512_mask_mov_epi8(_mm512_mask_mov_epi8(source, up_swapped, to_up), down_swapped, to_down);
  const __m512i from0 = _mm512_cvtepu8_epi16(_mm512_maskz_extracti64x4_epi64(0xFF, from, 0));
  const __m512i from1 = _mm512_cvtepu8_epi16(_mm512_maskz_extracti64x4_epi64(0xFF, from, 1));
  _mm512_storeu_si512(first, _mm512_permutex2var_epi16(x0, from0, x1));
  _mm512_storeu_si512(first + 32, _mm512_permutex2var_epi16(x0, from1, x1));
  // the cut: the first unswapped stop up (m past the last) or the last swapped stop down
  const std::size_t next_up =
      swaps < ups ? static_cast<std::size_t>(std::countr_zero(up & ~up_swapped)) : m;
  const std::size_t last_down =
      swaps > 0 ? static_cast<std::size_t>(std::countr_zero(down_swapped)) : m;
  return first + std::min(next_up, last_down);
}

/// @brief libstdc++'s partition step (introsort_partition with tagged_greater) on tagged
/// elements, for a part of at most tagged_limit (tagged_partition64_vbmi2 up to 64): the stops of
/// both scans are read off the values before any swap (every position between the scans is
/// untouched, as in byte_partition), as two ascending lists of positions made by one word compress
/// per 32 elements (`up` and `down` hold m + 33 each); then the i-th stop up is swapped with the
/// i-th stop down from the top while they have not crossed, one load of each a swap instead
/// of a bit scan of each. The scan down stops at the pivot (position 0), the scan up at a
/// sentinel m; the cut is the first unswapped stop up or the last swapped stop down,
/// whichever comes first.
RADAR_EXTRACT_VBMI2_TARGET inline tagged* tagged_partition_vbmi2(tagged* first, tagged* last,
                                                                 std::uint16_t* up,
                                                                 std::uint16_t* down) noexcept {
  const auto m = static_cast<std::size_t>(last - first);
  if (m <= 64) return tagged_partition64_vbmi2(first, m);
  std::iter_swap(first, tagged_median(first, m));
  const unsigned p = first[0] >> 8U;
  const __m512i at_most = _mm512_set1_epi16(static_cast<short>(p << 8U | 0xFFU));
  const __m512i at_least = _mm512_set1_epi16(static_cast<short>(p << 8U));
  const __m512i step = _mm512_set1_epi16(32);
  __m512i position = _mm512_set_epi16(31, 30, 29, 28, 27, 26, 25, 24, 23, 22, 21, 20, 19, 18, 17,
                                      16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  std::size_t ups = 0;
  std::size_t downs = 0;
  __mmask32 after_pivot = ~__mmask32{1};  // the scan up starts after the pivot
  for (std::size_t w = 0; w < m; w += 32) {
    const __mmask32 inside = m - w >= 32 ? ~__mmask32{0} : (__mmask32{1} << (m - w)) - 1;
    const __m512i x = _mm512_maskz_loadu_epi16(inside, first + w);
    const __mmask32 u = _mm512_mask_cmple_epu16_mask(inside & after_pivot, x, at_most);
    const __mmask32 d = _mm512_mask_cmpge_epu16_mask(inside, x, at_least);
    _mm512_storeu_si512(up + ups, _mm512_maskz_compress_epi16(u, position));
    _mm512_storeu_si512(down + downs, _mm512_maskz_compress_epi16(d, position));
    ups += static_cast<std::size_t>(std::popcount(static_cast<std::uint32_t>(u)));
    downs += static_cast<std::size_t>(std::popcount(static_cast<std::uint32_t>(d)));
    position = _mm512_add_epi16(position, step);
    after_pivot = ~__mmask32{0};
  }
  up[ups] = static_cast<std::uint16_t>(m);
  // downs >= 1 (the pivot), and every stop up is past it, so the loop ends by position 0
  const std::uint16_t* u = up;
  const std::uint16_t* d = down + downs - 1;
  std::size_t last_down = m;
  for (;;) {
    const std::size_t lo = *u;
    const std::size_t hi = *d;
    if (lo >= hi) return first + std::min(lo, last_down);
    std::swap(first[lo], first[hi]);
    last_down = hi;
    ++u;
    --d;
  }
}

/// The bytes of `p[0, size)` at or above `t`, in order, into `bytes` (size + 64 places), and
/// which pass as one 64-bit mask per 64-byte word into `masks` ((size + 63) / 64 places);
/// returns how many pass. One compare, byte compress and store a word, no branch on the data.
RADAR_EXTRACT_VBMI2_TARGET inline std::size_t compress_passing_vbmi2(
    const std::uint8_t* p, std::size_t size, std::uint8_t t, std::uint8_t* bytes,
    std::uint64_t* masks) noexcept {
  const __m512i threshold = _mm512_set1_epi8(static_cast<char>(t));
  std::size_t n = 0;
  for (std::size_t i = 0; i < size; i += 64) {
    const __mmask64 inside = size - i >= 64 ? ~__mmask64{0} : (__mmask64{1} << (size - i)) - 1;
    const __m512i x = _mm512_maskz_loadu_epi8(inside, p + i);
    const __mmask64 pass = _mm512_mask_cmpge_epu8_mask(inside, x, threshold);
    _mm512_storeu_si512(bytes + n, _mm512_maskz_compress_epi8(pass, x));
    masks[i / 64] = static_cast<std::uint64_t>(pass);
    n += static_cast<std::size_t>(std::popcount(static_cast<std::uint64_t>(pass)));
  }
  return n;
}

/// elements[j] = bytes[j] << 8 | j for j < n <= tagged_limit (elements: n + 32 places).
RADAR_EXTRACT_VBMI2_TARGET inline void tag_bytes_vbmi2(const std::uint8_t* bytes, std::size_t n,
                                                       tagged* elements) noexcept {
  const __m512i step = _mm512_set1_epi16(32);
  __m512i tag = _mm512_set_epi16(31, 30, 29, 28, 27, 26, 25, 24, 23, 22, 21, 20, 19, 18, 17, 16, 15,
                                 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  for (std::size_t j = 0; j < n; j += 32) {
    const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(bytes + j));
    const __m512i value = _mm512_slli_epi16(_mm512_cvtepu8_epi16(b), 8);
    _mm512_storeu_si512(elements + j, _mm512_or_si512(value, tag));
    tag = _mm512_add_epi16(tag, step);
  }
}

/// The bin of the passing list's j-th entry for each of the ascending `tags`: a walk over the
/// gate's masks and one bit deposit a tag.
RADAR_EXTRACT_VBMI2_TARGET inline void bins_of_tags_vbmi2(
    const std::uint64_t* masks, const std::uint16_t* tags, std::size_t count,
    const std::uint8_t* bytes, std::uint32_t first_bin, ranked_bin<std::uint8_t>* out) noexcept {
  std::size_t word = 0;
  std::size_t before = 0;  // passing bins in the words before `word`
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t j = tags[i];
    for (auto here = static_cast<std::size_t>(std::popcount(masks[word])); before + here <= j;
         here = static_cast<std::size_t>(std::popcount(masks[word]))) {
      before += here;
      ++word;
    }
    const std::uint64_t bit = _pdep_u64(std::uint64_t{1} << (j - before), masks[word]);
    out[i] = {bytes[j],
              first_bin + static_cast<std::uint32_t>(
                              word * 64 + static_cast<std::size_t>(std::countr_zero(bit)))};
  }
}
#undef RADAR_EXTRACT_VBMI2_TARGET
#endif

/// @brief authors_byte_top_k_row's kept bins on a CPU with AVX-512 VBMI2
/// (simd::cpu_has_avx512_vbmi2), from the bytes alone: the passing bytes are compressed out of the
/// row (no bin is built), each tagged with its index in the passing list, libstdc++'s introsort is
/// followed on the 16-bit tagged elements (introsort_prefix with tagged_partition_vbmi2; the
/// comparisons see the bytes only, so every step, the heap-sort fallback's included, moves the
/// elements as it moves the bins), and only the kept tags become bins (bins_of_tags_vbmi2). Returns
/// false, leaving `top` alone, where it does not apply (no such CPU, or more than tagged_limit
/// passing bins); with at most 16 passing bins `top` is left as it is (libstdc++'s stable
/// insertion sort keeps byte_top_k_row's bins) and it returns true.
inline bool authors_tagged_top_k_row(const std::uint8_t* row, cfar::bin_span cols, std::size_t k,
                                     std::uint8_t byte_floor, int cut_value, std::size_t equal_kept,
                                     tagged_replay_scratch& s,
                                     std::vector<ranked_bin<std::uint8_t>>& top) {
#if defined(__x86_64__) || defined(__i386__)
  if (!radar_extract::detail::simd::cpu_has_avx512_vbmi2()) return false;
  const std::size_t size = cols.size();
  if (s.bytes.size() < size + 64) s.bytes.resize(size + 64);
  if (s.masks.size() < (size + 63) / 64) s.masks.resize((size + 63) / 64);
  const std::size_t n =
      compress_passing_vbmi2(row + cols.first, size, byte_floor, s.bytes.data(), s.masks.data());
  if (n > tagged_limit) return false;
  if (n <= static_cast<std::size_t>(introsort_block)) return true;
  if (s.elements.size() < tagged_limit + 64) {
    s.elements.resize(tagged_limit + 64);  // a part of up to 64 is read and written whole
    s.up.resize(tagged_limit + 33);
    s.down.resize(tagged_limit + 33);
  }
  tagged* const e = s.elements.data();
  tag_bytes_vbmi2(s.bytes.data(), n, e);
  std::uint16_t* const up = s.up.data();
  std::uint16_t* const down = s.down.data();
  auto less = [](tagged a, tagged b) { return (a >> 8) > (b >> 8); };
  auto partition = [up, down](tagged* f, tagged* l) {
    return tagged_partition_vbmi2(f, l, up, down);
  };
  const tagged* const end = introsort_prefix(e, e + n, k, less, partition);
  // the stable final insertion sort keeps all above the cut and the first `equal_kept` at it
  constexpr std::size_t ranked_tags = 16;
  if (s.kept.size() < k + 1 + ranked_tags) s.kept.resize(k + 1 + ranked_tags);
  std::uint16_t* const kept_tags = s.kept.data();
  std::size_t kept = 0;
  std::size_t equal_seen = 0;
  for (const tagged* i = e; i != end; ++i) {
    const int x = *i >> 8;
    const bool keep = x > cut_value || (x == cut_value && equal_seen < equal_kept);
    equal_seen += x == cut_value ? 1U : 0U;
    kept_tags[kept] = static_cast<std::uint16_t>(*i & 0xFFU);  // k + 1 places: write first
    kept += keep ? 1U : 0U;
  }
  // tag order is bin order; the tags are distinct, so a few kept ones go straight to their
  // rank (no branch on the data, which the sort's insertion loop missed)
  std::uint16_t* sorted = kept_tags;
  if (kept <= ranked_tags) {
    sorted = kept_tags + ranked_tags;
    for (std::size_t i = 0; i < kept; ++i) {
      std::size_t rank = 0;
      for (std::size_t j = 0; j < kept; ++j) rank += kept_tags[j] < kept_tags[i] ? 1U : 0U;
      sorted[rank] = kept_tags[i];
    }
  } else {
    std::sort(kept_tags, kept_tags + kept);
  }
  bins_of_tags_vbmi2(s.masks.data(), sorted, kept, s.bytes.data(),
                     static_cast<std::uint32_t>(cols.first), top.data());
  return true;
#else
  (void)row, (void)cols, (void)k, (void)byte_floor, (void)cut_value, (void)equal_kept, (void)s,
      (void)top;
  return false;
#endif
}

}  // namespace radar_extract::extractors::detail
