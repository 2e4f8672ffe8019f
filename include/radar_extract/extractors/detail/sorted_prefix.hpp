// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <iterator>
#include <utility>

namespace radar_extract::extractors::detail {

/// Blocks of at most this many elements are left to the final insertion sort (libstdc++'s
/// `_S_threshold`).
inline constexpr std::ptrdiff_t introsort_block = 16;

/// libstdc++'s pivot choice: the median of (first + 1, middle, last - 1).
template <class It, class Less>
It introsort_median(It first, It last, Less& less) {
  const It a = first + 1;
  const It b = first + (last - first) / 2;
  const It c = last - 1;
  if (less(*a, *b)) {
    if (less(*b, *c)) return b;
    if (less(*a, *c)) return c;
    return a;
  }
  if (less(*a, *c)) return a;
  if (less(*b, *c)) return c;
  return b;
}

/// libstdc++'s pivot choice swapped to `first`.
template <class It, class Less>
void introsort_median_to_first(It first, It last, Less& less) {
  std::iter_swap(first, introsort_median(first, last, less));
}

/// libstdc++'s pivot step: introsort_median_to_first, then [first + 1, last) is partitioned
/// around it without bound checks (the median of three guards both scans); returns the cut.
template <class It, class Less>
It introsort_partition(It first, It last, Less& less) {
  introsort_median_to_first(first, last, less);
  It lo = first + 1;
  It hi = last;
  while (true) {
    while (less(*lo, *first)) ++lo;
    --hi;
    while (less(*first, *hi)) --hi;
    if (!(lo < hi)) return lo;
    std::iter_swap(lo, hi);
    ++lo;
  }
}

/// The introsort loop over [first, last), skipping every right part that lies at or after
/// `need`; `end` becomes the smallest part boundary at or after `need`. `partition(f, l)` is
/// introsort_partition's step (or one giving the same cut and order).
template <class It, class Less, class Partition>
void introsort_prefix_loop(It first, It last, int depth, It need, It& end, Less& less,
                           Partition& partition) {
  while (last - first > introsort_block) {
    if (depth == 0) {
      std::partial_sort(first, last, last, less);  // libstdc++'s heap-sort fallback
      return;
    }
    --depth;
    const It cut = partition(first, last);
    if (cut < need) {
      introsort_prefix_loop(cut, last, depth, need, end, less, partition);
    } else if (cut < end) {
      end = cut;
    }
    last = cut;
  }
}

/// @brief Puts into [first, first + k) exactly what `std::sort(first, last, less)` puts there
/// with libstdc++ (GCC's standard library), in the same order, also among elements `less`
/// considers equal — for an unstable sort that depends on the algorithm, so this follows
/// libstdc++'s introsort step for step (median-of-three pivot, unguarded partition, heap sort
/// below depth 2 floor(log2 n), insertion sort of blocks of <= 16) but never enters a part
/// that lies wholly at or after position k: every element of a later part compares not less
/// than every element of an earlier one, so nothing crosses a part boundary afterwards and the
/// prefix does not depend on how those parts end up. Expected O(n + k log k) instead of
/// O(n log n). The order of [first + k, last) is unspecified. Only the heap-sort fallback (a
/// part still longer than 16 after 2 floor(log2 n) partitions: adversarial input) calls the
/// build's own std::partial_sort, as libstdc++ does; elsewhere the result does not depend on
/// the standard library this is built with (tests check it against std::sort on libstdc++).
/// The introsort of `sorted_prefix` up to its final insertion sort: returns the first part
/// boundary at or after position min(k, n); [first, that boundary) then holds, in the order
/// the final insertion sort starts from, every element std::sort puts in the first k places.
template <class It, class Less, class Partition>
It introsort_prefix(It first, It last, std::size_t k, Less& less, Partition& partition) {
  const std::ptrdiff_t n = last - first;
  const It need = first + std::min(static_cast<std::ptrdiff_t>(k), n);
  It end = last;
  const int depth = 2 * (static_cast<int>(std::bit_width(static_cast<std::size_t>(n))) - 1);
  introsort_prefix_loop(first, last, depth, need, end, less, partition);
  return end;
}

/// introsort_prefix with libstdc++'s own partition step.
template <class It, class Less>
It introsort_prefix(It first, It last, std::size_t k, Less& less) {
  auto partition = [&less](It f, It l) { return introsort_partition(f, l, less); };
  return introsort_prefix(first, last, k, less, partition);
}

/// The stable insertion sort of [first, last) (libstdc++'s final insertion sort).
template <class It, class Less>
void insertion_sort(It first, It last, Less& less) {
  if (first == last) return;
  for (It i = first + 1; i < last; ++i) {
    auto v = std::move(*i);
    It j = i;
    for (; j != first && less(v, *(j - 1)); --j) *j = std::move(*(j - 1));
    *j = std::move(v);
  }
}

/// @brief Puts into [first, first + k) exactly what `std::sort(first, last, less)` puts there
/// with libstdc++ (GCC's standard library), in the same order, also among elements `less`
/// considers equal — for an unstable sort that depends on the algorithm, so this follows
/// libstdc++'s introsort step for step (median-of-three pivot, unguarded partition, heap sort
/// below depth 2 floor(log2 n), insertion sort of blocks of <= 16) but never enters a part
/// that lies wholly at or after position k: every element of a later part compares not less
/// than every element of an earlier one, so nothing crosses a part boundary afterwards and the
/// prefix does not depend on how those parts end up. Expected O(n + k log k) instead of
/// O(n log n). The order of [first + k, last) is unspecified. Only the heap-sort fallback (a
/// part still longer than 16 after 2 floor(log2 n) partitions: adversarial input) calls the
/// build's own std::partial_sort, as libstdc++ does; elsewhere the result does not depend on
/// the standard library this is built with (tests check it against std::sort on libstdc++).
template <class It, class Less>
void sorted_prefix(It first, It last, std::size_t k, Less less) {
  if (last - first < 2 || k == 0) return;
  insertion_sort(first, introsort_prefix(first, last, k, less), less);
}

/// @brief Puts into [first, first + k) the elements `sorted_prefix` puts there, in an
/// unspecified order (for a caller that orders them by another key). The final insertion sort
/// is stable, so of the block before the boundary it keeps the elements better than the k-th
/// best and, of those equal to it, the first ones by position; they are moved to the front in
/// one pass instead of sorting the block. Up to 16 kept elements; more take the insertion sort.
template <class It, class Less>
void selected_prefix(It first, It last, std::size_t k, Less less) {
  const std::ptrdiff_t n = last - first;
  if (n < 2 || k == 0) return;
  const It end = introsort_prefix(first, last, k, less);
  const std::ptrdiff_t keep = std::min(static_cast<std::ptrdiff_t>(k), n);
  if (end - first <= keep) return;  // the whole block is kept
  if (keep > introsort_block) {
    insertion_sort(first, end, less);
    return;
  }
  // The k-th best of the block by (less, position): the weakest of the best `keep` so far.
  std::array<It, introsort_block> best{};
  std::ptrdiff_t size = 0;
  for (It i = first; i < end; ++i) {
    if (size == keep && !less(*i, *best[static_cast<std::size_t>(size - 1)])) continue;
    std::ptrdiff_t pos = size < keep ? size++ : size - 1;
    for (; pos > 0 && less(*i, *best[static_cast<std::size_t>(pos - 1)]); --pos)
      best[static_cast<std::size_t>(pos)] = best[static_cast<std::size_t>(pos - 1)];
    best[static_cast<std::size_t>(pos)] = i;
  }
  const auto cut = *best[static_cast<std::size_t>(keep - 1)];  // a copy: the pass moves it
  std::ptrdiff_t equal_kept = 0;  // of the kept elements, how many are equal to the cut
  for (std::ptrdiff_t i = 0; i < keep; ++i)
    equal_kept += less(*best[static_cast<std::size_t>(i)], cut) ? 0 : 1;
  It out = first;
  for (It i = first; i < end; ++i) {
    if (less(*i, cut) || (!less(cut, *i) && equal_kept-- > 0)) {
      std::iter_swap(out, i);
      ++out;
    }
  }
}

}  // namespace radar_extract::extractors::detail
