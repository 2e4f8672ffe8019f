// SPDX-License-Identifier: BSD-3-Clause
// The tagged replay (AVX-512 VBMI2) against libstdc++'s own steps: tagged_partition_vbmi2
// against introsort_partition on the same tagged elements (cut, whole order, the neighbours of
// the part untouched), and authors_byte_top_k_row's kept bins on both paths against
// libstdc++'s std::sort of the passing bins, on random and adversarial rows.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/extractors/detail/byte_tagged_replay.hpp>
#include <radar_extract/extractors/detail/byte_top_k.hpp>

#include "extractors/detail/authors_kept.hpp"

namespace ex = radar_extract::extractors;
namespace simd = radar_extract::detail::simd;
using bin = ex::detail::ranked_bin<std::uint8_t>;
using ex::detail::tagged;

namespace {

// Byte patterns of a part or row: random over `levels` values from `low`, all equal, ascending,
// descending, and an organ pipe (up then down), which stress the median of three.
std::vector<std::uint8_t> pattern(std::size_t n, int kind, int levels, int low, std::mt19937& rng) {
  std::uniform_int_distribution<int> d(0, levels - 1);
  std::vector<std::uint8_t> v(n);
  for (auto& b : v) b = static_cast<std::uint8_t>(std::min(255, low + d(rng)));
  if (kind == 1) std::fill(v.begin(), v.end(), static_cast<std::uint8_t>(low));
  if (kind == 2) std::sort(v.begin(), v.end());
  if (kind == 3) std::sort(v.begin(), v.end(), [](auto a, auto b) { return a > b; });
  if (kind == 4) {
    std::sort(v.begin(), v.end());
    std::reverse(v.begin() + static_cast<std::ptrdiff_t>(n / 2), v.end());
  }
  return v;
}

// McIlroy's adversary ("A killer adversary for quicksort", 1999): a std::sort of n indices
// whose values are fixed only when two unfixed ones meet, the pivot candidate being fixed
// lowest. The fixed values make median-of-three quicksort quadratic, so libstdc++'s introsort
// reaches its depth limit and the heap-sort fallback. Values 0 .. n (n: never fixed).
std::vector<int> quicksort_adversary(std::size_t n) {
  const int unfixed = static_cast<int>(n);
  std::vector<int> value(n, unfixed);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  int fixed = 0;
  std::size_t candidate = 0;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    if (value[x] == unfixed && value[y] == unfixed) value[x == candidate ? x : y] = fixed++;
    if (value[x] == unfixed)
      candidate = x;
    else if (value[y] == unfixed)
      candidate = y;
    return value[x] < value[y];
  });
  return value;
}

// One row's kept bins, on both paths, against what the authors' std::sort keeps; `tied` counts
// the runs that took a replay.
struct kept_check {
  ex::detail::byte_top_k_scratch scratch;
  std::vector<bin> top;
  std::vector<bin> all;
  std::size_t tied = 0;

  // The number of paths whose kept bins differ (0, 1 or 2).
  std::size_t mismatches(const std::vector<std::uint8_t>& row, radar_extract::cfar::bin_span cols,
                         std::size_t k, std::uint8_t floor) {
    const auto want = radar_extract::test::authors_kept(row.data(), cols, k, floor);
    std::size_t failed = 0;
    for (const auto path : {simd::path::best, simd::path::vector}) {
      top.assign(k + 1, bin{0, 0});
      const auto cut = ex::detail::byte_top_k_row(row.data(), cols, k, floor, scratch, top);
      if (cut.tied) {
        ex::detail::authors_byte_top_k_row(row.data(), cols, k, floor, cut, scratch, all, top,
                                           path);
        tied += 1;
      }
      bool ok = cut.kept == want.size();
      for (std::size_t i = 0; ok && i < want.size(); ++i)
        ok = top[i].bin == want[i].bin && top[i].value == want[i].value;
      failed += ok ? 0U : 1U;
    }
    return failed;
  }
};

}  // namespace

TEST_CASE("tagged_partition_vbmi2 gives introsort_partition's cut and order, neighbours kept") {
  if (!simd::cpu_has_avx512_vbmi2()) {
    // without the CPU the replay must decline, so that the bins' replay runs
    ex::detail::tagged_replay_scratch s;
    std::vector<bin> top(4);
    const std::vector<std::uint8_t> row(100, 70);
    CHECK_FALSE(ex::detail::authors_tagged_top_k_row(row.data(), {0, 100}, 3, 64, 70, 3, s, top));
    MESSAGE("SKIPPED: this CPU has no AVX-512 VBMI2");
    return;
  }
#if defined(__x86_64__) || defined(__i386__)
  std::mt19937 rng(29U);
  std::vector<std::uint16_t> up(ex::detail::tagged_limit + 33);
  std::vector<std::uint16_t> down(ex::detail::tagged_limit + 33);
  auto less = [](tagged a, tagged b) { return ex::detail::tagged_greater(a, b); };
  std::size_t failures = 0;
  std::size_t cases = 0;
  for (std::size_t m = 17; m <= ex::detail::tagged_limit; m += m < 80 ? 1 : 7) {
    for (int kind = 0; kind < 5; ++kind) {
      for (const int levels : {1, 2, 3, 8, 256}) {
        const auto bytes = pattern(m, kind, levels, 64, rng);
        // (parts longer than 16 only, as the introsort partitions: the unguarded scans need them)
        // the part at an offset inside a buffer with other parts' elements around it
        const std::size_t at = 1 + m % 5;
        std::vector<tagged> buffer(at + m + 64);
        for (auto& e : buffer) e = static_cast<tagged>(rng());
        for (std::size_t i = 0; i < m; ++i)
          buffer[at + i] = static_cast<tagged>(std::size_t{bytes[i]} << 8U | i);
        std::vector<tagged> theirs = buffer;
        tagged* const first = theirs.data() + at;
        const auto cut_theirs = ex::detail::introsort_partition(first, first + m, less) - first;
        tagged* const ours = buffer.data() + at;
        const auto cut_ours =
            ex::detail::tagged_partition_vbmi2(ours, ours + m, up.data(), down.data()) - ours;
        // the whole buffer: the part's order and everything around it
        const bool ok = cut_ours == cut_theirs && buffer == theirs;
        if (!ok) MESSAGE("m = " << m << ", kind = " << kind << ", levels = " << levels);
        failures += ok ? 0U : 1U;
        ++cases;
      }
    }
  }
  CHECK(failures == 0);
  CHECK(cases > 2000);
#endif
}

TEST_CASE("authors_byte_top_k_row on both paths keeps what libstdc++'s std::sort keeps") {
#if !defined(__GLIBCXX__)
  MESSAGE("SKIPPED: the reference is libstdc++'s std::sort; this build uses another library");
#else
  // rows whose passing bins are random, all equal, ascending, descending or an organ pipe, 17 to
  // 300 of them (past tagged_limit the bins' replay runs), k from 1 to the passing count - 1
  std::size_t failures = 0;
  std::mt19937 rng(31U);
  kept_check check;
  for (int rep = 0; rep < 1500; ++rep) {
    const std::size_t passing = 17 + static_cast<std::size_t>(rep * 7 % 284);
    const int kind = rep % 5;
    const int levels = 1 + rep % 4 * (rep % 3 == 0 ? 1 : 20);
    const std::size_t ks[] = {1, 2, 5, 16, 17, passing - 1};
    const std::size_t k = ks[static_cast<std::size_t>(rep) % 6];
    // below-floor bytes between the passing ones, a gate not a multiple of 64 and not at 0
    const auto bytes = pattern(passing, kind, levels, 64, rng);
    std::vector<std::uint8_t> row(7 + 3 * passing + static_cast<std::size_t>(rep % 61), 20);
    std::uniform_int_distribution<std::size_t> gap(0, 2);
    std::size_t j = 5;
    for (const auto b : bytes) {
      row[j] = b;
      j += 1 + gap(rng);
    }
    const radar_extract::cfar::bin_span cols{5, row.size()};
    const std::size_t failed = check.mismatches(row, cols, k, 64);
    if (failed > 0) MESSAGE("rep = " << rep << ", passing = " << passing << ", k = " << k);
    failures += failed;
  }
  CHECK(failures == 0);
  CHECK(check.tied > 1500);
#endif
}

TEST_CASE("authors_byte_top_k_row keeps what std::sort keeps on quicksort-adversarial rows") {
#if !defined(__GLIBCXX__)
  MESSAGE("SKIPPED: the reference is libstdc++'s std::sort; this build uses another library");
#else
  // The adversary's values as bytes counted down from 255 (the authors sort descending, so
  // their comparisons answer as the adversary's ascending ones), distinct or two to a byte;
  // floors and gate starts away from the other cases' 64 and 5.
  std::size_t failures = 0;
  kept_check check;
  for (const std::size_t passing : {std::size_t{40}, std::size_t{64}, std::size_t{100},
                                    std::size_t{200}, std::size_t{256}, std::size_t{300}}) {
    const auto value = quicksort_adversary(passing);
    for (const int per_byte : {1, 2}) {
      if (passing / static_cast<std::size_t>(per_byte) > 200) continue;  // bytes from 55 up
      for (const std::size_t start : {std::size_t{0}, std::size_t{3}, std::size_t{70}}) {
        std::vector<std::uint8_t> row(start + 2 * passing + 9, 1);
        for (std::size_t i = 0; i < passing; ++i)
          row[start + 2 * i] = static_cast<std::uint8_t>(255 - value[i] / per_byte);
        const radar_extract::cfar::bin_span cols{start, row.size()};
        const std::uint8_t floor = static_cast<std::uint8_t>(per_byte == 1 ? 50 : 120);
        for (const std::size_t k :
             {std::size_t{1}, std::size_t{16}, std::size_t{17}, passing / 2, passing - 1}) {
          const std::size_t failed = check.mismatches(row, cols, k, floor);
          if (failed > 0)
            MESSAGE("passing = " << passing << ", per byte = " << per_byte << ", k = " << k);
          failures += failed;
        }
      }
    }
  }
  CHECK(failures == 0);
  CHECK(check.tied > 30);
#endif
}
