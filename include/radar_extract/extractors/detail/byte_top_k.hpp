// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <radar_extract/cfar/range_gate.hpp>
#include <radar_extract/detail/simd/prefetch.hpp>
#include <radar_extract/extractors/detail/byte_group_maxima.hpp>
#include <radar_extract/extractors/detail/byte_masks.hpp>
#include <radar_extract/extractors/detail/byte_tagged_replay.hpp>
#include <radar_extract/extractors/detail/simd.hpp>
#include <radar_extract/extractors/detail/sorted_prefix.hpp>
#include <radar_extract/extractors/detail/top_k.hpp>

namespace radar_extract::extractors::detail {

/// The cut of one 8-bit row's k strongest passing bins.
struct byte_cut {
  int value = -1;              ///< the k-th largest passing byte; -1 with fewer than k passing
  std::size_t equal_kept = 0;  ///< of the kept bins, how many equal `value`
  bool tied = false;           ///< a passing bin equal to `value` is left out
  std::size_t kept = 0;        ///< bins written to the front of `top`
};

/// Reused buffers of byte_top_k_row.
struct byte_top_k_scratch {
  std::vector<ranked_bin<std::uint8_t>> candidates;  ///< the bytes at or above the bound
  std::vector<std::uint8_t> group_max;               ///< lane maxima of each 64-byte group
  std::vector<std::uint64_t> below;  ///< byte_partition's masks: at or below the pivot
  std::vector<std::uint64_t> above;  ///< at or above it
  std::vector<std::uint8_t> values;  ///< authors_byte_top_k_row: the passing bytes, in step
  tagged_replay_scratch replay;      ///< authors_tagged_top_k_row's buffers
};

/// @brief The k strongest bins of an 8-bit row in `cols` at or above `byte_floor`, into the
/// first `kept` places of `top` (at least k + 1 long) in ascending bin order, the nearer bin
/// winning a tie at the cut (what top_k_row selects), with few data-dependent branches: the time of
/// the branchy selection was in mispredictions (docs/performance.md, "K-strongest").
///
/// One pass takes the lane maxima of each 128-byte group (stored) and of the whole row; the
/// k-th largest of the row's lane maxima is k distinct bytes, so a lower bound of the cut.
/// A second pass reads only the groups whose maxima reach the bound and gathers their bytes
/// that do: on Oxford scans a handful per row. The cut and the kept bins then come from those
/// few candidates by counting, the kept ones written branch-free in bin order.
///
/// `next_row` (nullptr: none) is the row read after this one: the first pass asks the cache
/// for its bytes of `cols`, one request per cache line, so they arrive while this row is read
/// (a hint only; one instruction a line instead of a loop of its own).
///
/// 128-byte groups rather than 64: the first pass's stores, pointer steps and hints and the
/// second pass's tests come half as often (docs/performance.md, issue 18 session 16). The
/// first pass is byte_group_maxima: AVX2 on a CPU with it (`path::best`).
inline byte_cut byte_top_k_row(const std::uint8_t* row, cfar::bin_span cols, std::size_t k,
                               std::uint8_t byte_floor, byte_top_k_scratch& s,
                               std::vector<ranked_bin<std::uint8_t>>& top,
                               simd::path path = simd::path::best,
                               const std::uint8_t* next_row = nullptr) {
  using batch = simd::batch<std::uint8_t>;
  constexpr std::size_t w = batch::size;
  static_assert(w <= 64 && 64 % w == 0, "whole blocks per 64-bit mask");
  constexpr std::size_t group = byte_group;
  constexpr std::size_t line = simd::cache_line;
  const std::uint8_t* p = row + cols.first;
  const std::size_t n = cols.size();
  const std::size_t groups = path == simd::path::scalar ? 0 : n / group;
  if (s.group_max.size() < groups * w) s.group_max.resize(groups * w);
  if (s.candidates.size() < n) s.candidates.resize(n);
  std::uint8_t* gmax = s.group_max.data();
  const std::uint8_t* ahead = next_row != nullptr ? next_row + cols.first : p;
  const auto hint = [](const std::uint8_t* at) { simd::prefetch(at, 1); };
  if (groups > 0) {  // the tail's lines, which no group's hints are on
    for (std::size_t at = groups * group; at < n; at += line) hint(ahead + at);
    hint(ahead + n - 1);
  }
  const batch m = byte_group_maxima(p, groups, gmax, ahead, path);
  const int bound = groups > 0 && k <= w ? kth_largest_lane(m, k) : 0;
  const int t = std::max(bound, int{byte_floor});

  // The candidates: every byte >= t, in bin order (bins below t can neither be kept nor tie).
  ranked_bin<std::uint8_t>* c = s.candidates.data();
  std::size_t count = 0;
  const batch threshold(static_cast<std::uint8_t>(t));
  const auto gather = [&](std::size_t base, std::uint64_t mask) {
    for (; mask != 0; mask &= mask - 1) {
      const std::size_t i = base + static_cast<std::size_t>(std::countr_zero(mask));
      c[count++] = {p[i], static_cast<std::uint32_t>(cols.first + i)};
    }
  };
  for (std::size_t g0 = 0; g0 < groups; g0 += 64) {
    // a bit per group that reaches t, then only those groups' bytes
    const std::size_t g1 = std::min(groups, g0 + 64);
    std::uint64_t hits = 0;
    for (std::size_t g = g0; g < g1; ++g) {
      const bool hit =
          xsimd::any(simd::at_least_u8(batch::load_unaligned(gmax + g * w), threshold));
      hits |= std::uint64_t{hit} << (g - g0);
    }
    for (; hits != 0; hits &= hits - 1) {
      const std::size_t base = (g0 + static_cast<std::size_t>(std::countr_zero(hits))) * group;
      for (std::size_t h = 0; h < group; h += 64) {  // a 64-bit mask per 64 bytes
        std::uint64_t mask = 0;
        for (std::size_t b = 0; b < 64; b += w)
          mask |= simd::bits(simd::at_least_u8(batch::load_unaligned(p + base + h + b), threshold))
                  << b;
        gather(base + h, mask);
      }
    }
  }
  std::size_t i = groups * group;
  for (; path != simd::path::scalar && i + w <= n; i += w)
    gather(i, simd::bits(simd::at_least_u8(batch::load_unaligned(p + i), threshold)));
  if (path != simd::path::scalar && i < n && n >= w) {
    // the last bytes: the block ending at n, without the lanes already read
    const std::uint64_t m_last =
        simd::bits(simd::at_least_u8(batch::load_unaligned(p + n - w), threshold));
    gather(i, m_last >> (w - (n - i)));
    i = n;
  }
  for (; i < n; ++i) {
    c[count] = {p[i], static_cast<std::uint32_t>(cols.first + i)};
    count += p[i] >= t ? 1U : 0U;
  }

  byte_cut cut;
  if (count < k) {  // fewer than k pass (then t is the floor): all kept
    std::copy(c, c + count, top.begin());
    cut.kept = count;
    return cut;
  }
  // The cut: the smallest candidate value with fewer than k candidates above it (t at first).
  int v = t;
  std::size_t above = 0;
  std::size_t equal = 0;
  for (;;) {
    above = 0;
    equal = 0;
    int next = 256;
    for (std::size_t j = 0; j < count; ++j) {
      const int x = c[j].value;
      above += x > v ? 1U : 0U;
      equal += x == v ? 1U : 0U;
      next = std::min(next, x > v ? x : 256);
    }
    if (above < k) break;
    v = next;
  }
  cut.value = v;
  cut.equal_kept = k - above;
  cut.tied = equal > cut.equal_kept;
  ranked_bin<std::uint8_t>* out = top.data();
  std::size_t kept = 0;
  std::size_t equal_seen = 0;
  for (std::size_t j = 0; j < count; ++j) {
    const int x = c[j].value;
    const bool keep = x > v || (x == v && equal_seen < cut.equal_kept);
    equal_seen += x == v ? 1U : 0U;
    out[kept] = c[j];  // top has k + 1 places: the write comes before the count
    kept += keep ? 1U : 0U;
  }
  cut.kept = kept;
  return cut;
}

/// libstdc++'s partition step (introsort_partition, the authors' order: value descending) on
/// passing bins, from two bit masks instead of its two data-dependent scans: the scan up
/// stops at the values at or below the pivot, the scan down at those at or above it, and
/// the i-th stops of each are swapped while they have not crossed; where they cross, the cut
/// is the first stop up or the last swapped stop down, whichever comes first. Every position
/// between the scans is untouched, so the stops can be read off the values before any swap.
/// `values[i]` is `first[i].value`, kept so (swapped with the bins): the masks compare those
/// bytes directly; it is read up to the part's length rounded up to 64.
///
/// Both scans run without a bound check, as libstdc++'s do: the scan down stops at the pivot
/// itself (bit 0 of `above`, never swapped), the scan up at a sentinel word after the last
/// (its stop lies past every stop down, so it only ends the loop). The bins are swapped as
/// one 64-bit word: with the masks' words, pointers and both stops in registers the loop is
/// ~35 instructions a swap (the bound checks and the bin's two fields took ~45). `path`:
/// pivot_masks' (AVX2 on a CPU with it).
template <class It>
It byte_partition(It first, It last, std::uint8_t* values, std::vector<std::uint64_t>& below,
                  std::vector<std::uint64_t>& above, simd::path path = simd::path::best) {
  using entry = ranked_bin<std::uint8_t>;
  static_assert(sizeof(entry) == sizeof(std::uint64_t) && std::is_trivially_copyable_v<entry>,
                "a bin is swapped as one 64-bit word");
  auto greater = [](std::uint8_t a, std::uint8_t b) { return a > b; };
  const auto m = static_cast<std::size_t>(last - first);
  const std::ptrdiff_t median = introsort_median(values, values + m, greater) - values;
  std::iter_swap(first, first + median);
  std::swap(values[0], values[median]);
  const std::size_t words = (m + 63) / 64;
  if (below.size() < words + 1) {
    below.resize(words + 1);
    above.resize(words + 1);
  }
  // locals, so that the byte swaps below do not make the compiler reload them
  std::uint64_t* const bw = below.data();
  std::uint64_t* const aw = above.data();
  entry* const e = &*first;
  pivot_masks(values, m, values[0], bw, aw, path);
  bw[0] &= ~std::uint64_t{1};  // the scan up starts after the pivot
  bw[words] = 1;               // its sentinel: position 64 * words >= m
  // each scan's word and the position of its bit 0, so that a stop is one bit scan and add
  std::size_t wu = 0;
  std::size_t up_base = 0;
  std::uint64_t up = bw[0];
  std::size_t wd = words - 1;
  std::size_t down_base = wd * 64;
  std::uint64_t down = aw[wd];
  std::size_t last_down = m;
  for (;;) {
    while (up == 0) {
      up = bw[++wu];
      up_base += 64;
    }
    while (down == 0) {  // bit 0 of aw[0], the pivot, is never cleared
      down = aw[--wd];
      down_base -= 64;
    }
    const auto top_bit = static_cast<unsigned>(63 - std::countl_zero(down));
    const std::size_t lo = up_base + static_cast<unsigned>(std::countr_zero(up));
    const std::size_t hi = down_base + top_bit;
    if (lo >= hi) return first + static_cast<std::ptrdiff_t>(std::min(lo, last_down));
    up &= up - 1;
    down ^= std::uint64_t{1} << top_bit;
    std::uint64_t a;
    std::uint64_t b;
    std::memcpy(&a, e + lo, sizeof a);
    std::memcpy(&b, e + hi, sizeof b);
    std::memcpy(e + lo, &b, sizeof b);
    std::memcpy(e + hi, &a, sizeof a);
    const std::uint8_t x = values[lo];
    values[lo] = values[hi];
    values[hi] = x;
    last_down = hi;
  }
}

/// Every bin of `cols` at or above `t` in bin order, into `bins` and its byte into `values`
/// (each with room for cols.size());
/// returns how many. One 64-bit mask per 64 bytes (at_least_masks: AVX2 on a CPU with it,
/// `path::best`, for up to 32 words at a time), then its bits, with every pointer and the
/// count in registers (a callback's captures were reloaded after each byte store: 24
/// instructions a bin instead of 8).
inline std::size_t passing_bytes(const std::uint8_t* row, cfar::bin_span cols, std::uint8_t t,
                                 ranked_bin<std::uint8_t>* bins, std::uint8_t* values,
                                 simd::path path = simd::path::best) noexcept {
  using batch = simd::batch<std::uint8_t>;
  constexpr std::size_t w = batch::size;
  constexpr std::size_t chunk = 32;  // words of masks a step
  const std::uint8_t* p = row + cols.first;
  const std::size_t size = cols.size();
  const auto first_bin = static_cast<std::uint32_t>(cols.first);
  std::size_t n = 0;
  const auto take = [&](std::size_t base, std::uint64_t mask) {
    for (; mask != 0; mask &= mask - 1) {
      const std::size_t i = base + static_cast<std::size_t>(std::countr_zero(mask));
      const std::uint8_t x = p[i];
      bins[n] = {x, first_bin + static_cast<std::uint32_t>(i)};
      values[n] = x;
      ++n;
    }
  };
  std::size_t i = 0;
  if (path != simd::path::scalar) {
    std::uint64_t masks[chunk];
    for (std::size_t words = size / 64; words > 0;) {
      const std::size_t step = words < chunk ? words : chunk;
      at_least_masks(p + i, step, t, masks, path);
      for (std::size_t j = 0; j < step; ++j) take(i + j * 64, masks[j]);
      i += step * 64;
      words -= step;
    }
    const batch threshold(t);
    for (; i + w <= size; i += w)
      take(i, simd::bits(simd::at_least_u8(batch::load_unaligned(p + i), threshold)));
    if (i < size && size >= w) {
      // the last bytes: the block ending at size, without the lanes already read
      const std::uint64_t last =
          simd::bits(simd::at_least_u8(batch::load_unaligned(p + size - w), threshold));
      take(i, last >> (w - (size - i)));
      i = size;
    }
  }
  for (; i < size; ++i) {
    const std::uint8_t x = p[i];
    bins[n] = {x, first_bin + static_cast<std::uint32_t>(i)};
    values[n] = x;
    n += x >= t ? 1U : 0U;
  }
  return n;
}

/// The bins the authors' unstable `std::sort` keeps on a tied 8-bit row (authors_top_k_row's
/// set), into the first `cut.kept` places of `top` (at least k + 1 long) in ascending bin
/// order, given the row's `cut` from byte_top_k_row: libstdc++'s introsort is followed up to
/// its final insertion sort (detail::introsort_prefix, with byte_partition); that sort is
/// stable, so of the block it leaves it keeps every bin above the cut and the first
/// `cut.equal_kept` equal to it, picked in one branch-free pass. `all` is scratch.
///
/// `top` holds byte_top_k_row's bins of this row on entry: with at most 16 passing bins
/// libstdc++ sorts by its stable insertion sort alone, which keeps what byte_top_k_row keeps,
/// so `top` is left as it is. The count comes from the collection itself (a separate count of
/// the passing bytes first scanned most of the row once more on the rows that replay).
///
/// With `path::best` on a CPU with AVX-512 VBMI2 the replay runs on the bytes alone
/// (authors_tagged_top_k_row, up to tagged_limit passing bins); the bins' replay below is the
/// portable path (and the one callgrind runs: it does not run AVX-512).
inline void authors_byte_top_k_row(const std::uint8_t* row, cfar::bin_span cols, std::size_t k,
                                   std::uint8_t byte_floor, const byte_cut& cut,
                                   byte_top_k_scratch& s,
                                   std::vector<ranked_bin<std::uint8_t>>& all,
                                   std::vector<ranked_bin<std::uint8_t>>& top,
                                   simd::path path = simd::path::best) {
  // the CPU is checked here: the call's arguments and prologue alone cost the bins' path ~60
  // instructions a tied row (callgrind, which runs that path)
  if (path == simd::path::best && simd::cpu_has_avx512_vbmi2() &&
      authors_tagged_top_k_row(row, cols, k, byte_floor, cut.value, cut.equal_kept, s.replay, top))
    return;
  // the passing bins in bin order, their bytes beside them for byte_partition's masks
  if (all.size() < cols.size()) all.resize(cols.size());
  if (s.values.size() < cols.size() + 64) s.values.resize(cols.size() + 64);
  std::uint8_t* values = s.values.data();
  const std::size_t n = passing_bytes(row, cols, byte_floor, all.data(), values);
  if (n <= static_cast<std::size_t>(introsort_block)) return;
  const auto key = [](std::uint8_t b) { return static_cast<float>(b); };
  auto less = authors_order<std::uint8_t>(key);
  using it = std::vector<ranked_bin<std::uint8_t>>::iterator;
  const it first = all.begin();
  // a heap-sorted part desynchronises its bytes, but no later partition reads that part
  auto partition = [&s, first, values](it f, it l) {
    return byte_partition(f, l, values + (f - first), s.below, s.above);
  };
  const it end =
      introsort_prefix(first, first + static_cast<std::ptrdiff_t>(n), k, less, partition);
  ranked_bin<std::uint8_t>* out = top.data();
  std::size_t kept = 0;
  std::size_t equal_seen = 0;
  for (auto i = first; i != end; ++i) {
    const int x = i->value;
    const bool keep = x > cut.value || (x == cut.value && equal_seen < cut.equal_kept);
    equal_seen += x == cut.value ? 1U : 0U;
    out[kept] = *i;  // top has k + 1 places: the write comes before the count
    kept += keep ? 1U : 0U;
  }
  std::sort(out, out + kept,
            [](const ranked_bin<std::uint8_t>& x, const ranked_bin<std::uint8_t>& y) {
              return x.bin < y.bin;
            });
}

}  // namespace radar_extract::extractors::detail
