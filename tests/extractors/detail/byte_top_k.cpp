// SPDX-License-Identifier: BSD-3-Clause
// byte_top_k_row against a plain selection (sort by value descending, then bin; the first k
// passing), and authors_byte_top_k_row against libstdc++'s std::sort of the passing bins
// itself, on rows with few levels (ties at the cut almost everywhere) and with strong peaks.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/extractors/detail/byte_top_k.hpp>

namespace ex = radar_extract::extractors;
namespace simd = radar_extract::detail::simd;
using bin = ex::detail::ranked_bin<std::uint8_t>;

namespace {

// A row of `n` bytes drawn from `levels` values spread over [0, 255], with a few peaks.
std::vector<std::uint8_t> row_of(std::size_t n, int levels, std::mt19937& rng) {
  std::uniform_int_distribution<int> level(0, levels - 1);
  std::vector<std::uint8_t> v(n);
  for (auto& b : v)
    b = static_cast<std::uint8_t>(levels == 1 ? 70 : 255 * level(rng) / (levels - 1));
  std::uniform_int_distribution<std::size_t> at(0, n == 0 ? 0 : n - 1);
  for (int peak = 0; peak < 4 && n > 0; ++peak) v[at(rng)] = 250;
  return v;
}

// The plain selection: passing bins by (value desc, bin asc), the first k, then by bin.
std::vector<bin> plain(const std::vector<std::uint8_t>& v, radar_extract::cfar::bin_span cols,
                       std::size_t k, std::uint8_t floor, bool& tied) {
  std::vector<bin> all;
  for (std::size_t j = cols.first; j < cols.last; ++j)
    if (v[j] >= floor) all.push_back({v[j], static_cast<std::uint32_t>(j)});
  std::sort(all.begin(), all.end(), [](const bin& a, const bin& b) {
    return a.value != b.value ? a.value > b.value : a.bin < b.bin;
  });
  tied = all.size() > k && all[k].value == all[k - 1].value;
  all.resize(std::min(k, all.size()));
  std::sort(all.begin(), all.end(), [](const bin& a, const bin& b) { return a.bin < b.bin; });
  return all;
}

// The first `kept` of `a` against all of `b`.
bool same(const std::vector<bin>& a, std::size_t kept, const std::vector<bin>& b) {
  if (kept != b.size()) return false;
  for (std::size_t i = 0; i < kept; ++i)
    if (a[i].value != b[i].value || a[i].bin != b[i].bin) return false;
  return true;
}

}  // namespace

TEST_CASE("byte_top_k_row keeps the plain selection's bins, nearer bin first on a tie") {
  std::mt19937 rng(11U);
  std::size_t cases = 0;
  std::size_t tied_cases = 0;
  ex::detail::byte_top_k_scratch scratch;
  std::vector<bin> top;
  for (const std::size_t n : {0U, 1U, 15U, 63U, 64U, 65U, 130U, 1000U, 1806U}) {
    for (const int levels : {1, 3, 8, 60, 256}) {
      for (const std::size_t k : {1U, 3U, 5U, 20U, 70U}) {
        for (const int floor : {0, 64, 90, 255}) {
          const auto v = row_of(n, levels, rng);
          const radar_extract::cfar::bin_span cols{n > 7 ? 3U : 0U, n > 7 ? n - 2 : n};
          bool tied = false;
          const auto want = plain(v, cols, k, static_cast<std::uint8_t>(floor), tied);
          for (const auto path : {simd::path::scalar, simd::path::vector, simd::path::best}) {
            top.assign(k + 1, bin{0, 0});
            const auto cut = ex::detail::byte_top_k_row(
                v.data(), cols, k, static_cast<std::uint8_t>(floor), scratch, top, path);
            CHECK_MESSAGE(same(top, cut.kept, want),
                          "n = " << n << ", levels = " << levels << ", k = " << k);
            CHECK(cut.tied == tied);
            if (want.size() == k) {
              CHECK(cut.value == std::min_element(want.begin(), want.end(), [](auto& a, auto& b) {
                                   return a.value < b.value;
                                 })->value);
            } else {
              CHECK(cut.value == -1);
            }
          }
          ++cases;
          tied_cases += tied ? 1U : 0U;
        }
      }
    }
  }
  CHECK(tied_cases > cases / 4);  // the ties are exercised
}

TEST_CASE("authors_byte_top_k_row keeps what libstdc++'s std::sort of the passing bins keeps") {
#if !defined(__GLIBCXX__)
  MESSAGE("SKIPPED: the reference is libstdc++'s std::sort; this build uses another library");
#else
  ex::detail::byte_top_k_scratch scratch;
  std::mt19937 rng(5U);
  std::size_t tied_cases = 0;
  std::vector<bin> top;
  std::vector<bin> all;
  for (const std::size_t n : {17U, 40U, 200U, 1806U}) {
    for (const int levels : {2, 3, 8, 60}) {
      for (const std::size_t k : {1U, 3U, 5U, 20U}) {
        for (int rep = 0; rep < 3; ++rep) {
          const auto v = row_of(n, levels, rng);
          const radar_extract::cfar::bin_span cols{0, n};
          const std::uint8_t floor = 64;
          top.assign(k + 1, bin{0, 0});
          const auto cut = ex::detail::byte_top_k_row(v.data(), cols, k, floor, scratch, top);
          if (!cut.tied) continue;
          ++tied_cases;
          std::vector<bin> want;
          for (std::size_t j = 0; j < n; ++j)
            if (v[j] >= floor) want.push_back({v[j], static_cast<std::uint32_t>(j)});
          std::sort(want.begin(), want.end(),
                    [](const bin& a, const bin& b) { return a.value > b.value; });
          want.resize(std::min(k, want.size()));
          std::sort(want.begin(), want.end(),
                    [](const bin& a, const bin& b) { return a.bin < b.bin; });
          ex::detail::authors_byte_top_k_row(v.data(), cols, k, floor, cut, scratch, all, top);
          CHECK_MESSAGE(same(top, cut.kept, want),
                        "n = " << n << ", levels = " << levels << ", k = " << k);
        }
      }
    }
  }
  CHECK(tied_cases > 50);
#endif
}

TEST_CASE("authors_byte_top_k_row around 16 passing bins: the stable rows and the first replays") {
#if !defined(__GLIBCXX__)
  MESSAGE("SKIPPED: the reference is libstdc++'s std::sort; this build uses another library");
#else
  // 0-40 passing bins of two or three levels (nearly every row tied), so that the rows with
  // at most 16, which keep byte_top_k_row's bins without a replay, and those just above meet
  ex::detail::byte_top_k_scratch scratch;
  std::mt19937 rng(17U);
  std::vector<bin> top;
  std::vector<bin> all;
  std::size_t small = 0;
  std::size_t replayed = 0;
  for (int rep = 0; rep < 3000; ++rep) {
    const std::size_t n = 20 + static_cast<std::size_t>(rep % 200);
    const std::size_t passing = static_cast<std::size_t>(rep % 41);
    const std::size_t k = 1 + static_cast<std::size_t>(rep % 7);
    std::vector<std::uint8_t> v(n, 10);  // below the floor
    std::uniform_int_distribution<int> level(0, 1 + rep % 2);
    std::uniform_int_distribution<std::size_t> at(0, n - 1);
    for (std::size_t i = 0; i < passing; ++i)
      v[at(rng)] = static_cast<std::uint8_t>(64 + level(rng));
    const radar_extract::cfar::bin_span cols{0, n};
    const std::uint8_t floor = 64;
    top.assign(k + 1, bin{0, 0});
    const auto cut = ex::detail::byte_top_k_row(v.data(), cols, k, floor, scratch, top);
    if (!cut.tied) continue;
    std::vector<bin> want;
    for (std::size_t j = 0; j < n; ++j)
      if (v[j] >= floor) want.push_back({v[j], static_cast<std::uint32_t>(j)});
    (want.size() <= 16 ? small : replayed) += 1;
    std::sort(want.begin(), want.end(),
              [](const bin& a, const bin& b) { return a.value > b.value; });
    want.resize(std::min(k, want.size()));
    std::sort(want.begin(), want.end(), [](const bin& a, const bin& b) { return a.bin < b.bin; });
    ex::detail::authors_byte_top_k_row(v.data(), cols, k, floor, cut, scratch, all, top);
    CHECK_MESSAGE(same(top, cut.kept, want), "rep = " << rep << ", n = " << n << ", k = " << k);
  }
  CHECK(small > 300);
  CHECK(replayed > 300);
#endif
}

TEST_CASE("byte_partition equals introsort_partition on many heavily tied parts, masks reused") {
  // parts of 17-300 bins with one to four levels in random order of sizes; half of them reuse
  // one pair of mask vectors (a shorter part after a longer one must not read the longer one's
  // words), the other half get zeroed vectors of exactly the size byte_partition needs, so a
  // scan up that missed its sentinel word would read past the allocation (ASan reports it)
  std::mt19937 rng(23U);
  std::vector<std::uint64_t> below;
  std::vector<std::uint64_t> above;
  auto less = [](const bin& a, const bin& b) { return a.value > b.value; };
  std::uniform_int_distribution<std::size_t> size(17, 300);
  std::size_t failures = 0;
  for (int rep = 0; rep < 4000; ++rep) {
    const std::size_t n = rep % 3 == 0 ? 17 + static_cast<std::size_t>(rep % 60) : size(rng);
    std::uniform_int_distribution<int> d(0, rep % 4);
    std::vector<bin> v(n);
    for (std::size_t i = 0; i < n; ++i)
      v[i] = {static_cast<std::uint8_t>(64 + d(rng)), static_cast<std::uint32_t>(i)};
    std::vector<bin> theirs = v;
    const auto cut_theirs = ex::detail::introsort_partition(theirs.begin(), theirs.end(), less);
    std::vector<std::uint8_t> values(n + 64, static_cast<std::uint8_t>(rng()));
    for (std::size_t i = 0; i < n; ++i) values[i] = v[i].value;
    // the AVX2 masks (on a CPU with them) and the batch loop's, alternately
    const auto path = rep % 2 == 0 ? simd::path::best : simd::path::vector;
    if (rep % 4 >= 2) {
      below = std::vector<std::uint64_t>((n + 63) / 64 + 1, 0);
      above = std::vector<std::uint64_t>((n + 63) / 64 + 1, 0);
    }
    const auto cut_ours =
        ex::detail::byte_partition(v.begin(), v.end(), values.data(), below, above, path);
    bool in_step = true;
    for (std::size_t i = 0; i < n; ++i) in_step = in_step && values[i] == v[i].value;
    const bool ok =
        cut_ours - v.begin() == cut_theirs - theirs.begin() && same(v, n, theirs) && in_step;
    if (!ok) MESSAGE("rep = " << rep << ", n = " << n);
    failures += ok ? 0U : 1U;
  }
  CHECK(failures == 0);
}

TEST_CASE("byte_partition gives introsort_partition's cut and order") {
  std::mt19937 rng(3U);
  std::vector<std::uint64_t> below;
  std::vector<std::uint64_t> above;
  auto less = [](const bin& a, const bin& b) { return a.value > b.value; };
  std::size_t cases = 0;
  // parts longer than 16 only, as the introsort partitions (the unguarded scans need them)
  for (const std::size_t n : {17U, 18U, 63U, 64U, 65U, 128U, 129U, 300U, 1806U}) {
    for (const int levels : {1, 2, 3, 8, 256}) {
      for (int rep = 0; rep < 6; ++rep) {
        std::uniform_int_distribution<int> d(0, levels - 1);
        std::vector<bin> v(n);
        for (std::size_t i = 0; i < n; ++i)
          v[i] = {static_cast<std::uint8_t>(d(rng)), static_cast<std::uint32_t>(i)};
        if (rep == 4)
          std::sort(v.begin(), v.end(),
                    [](const bin& a, const bin& b) { return a.value < b.value; });
        if (rep == 5) std::sort(v.begin(), v.end(), less);
        std::vector<bin> theirs = v;
        const auto cut_theirs = ex::detail::introsort_partition(theirs.begin(), theirs.end(), less);
        // the bytes beside the bins, with the padding byte_partition reads (odd bytes in it)
        std::vector<std::uint8_t> values(n + 64, 0xA5);
        for (std::size_t i = 0; i < n; ++i) values[i] = v[i].value;
        const auto path = rep % 2 == 0 ? simd::path::best : simd::path::vector;
        const auto cut_ours =
            ex::detail::byte_partition(v.begin(), v.end(), values.data(), below, above, path);
        CHECK_MESSAGE(cut_ours - v.begin() == cut_theirs - theirs.begin(),
                      "n = " << n << ", levels = " << levels << ", rep = " << rep);
        CHECK(same(v, n, theirs));
        bool in_step = true;  // the bytes follow their bins
        for (std::size_t i = 0; i < n; ++i) in_step = in_step && values[i] == v[i].value;
        CHECK(in_step);
        ++cases;
      }
    }
  }
  CHECK(cases == 9 * 5 * 6);
}

TEST_CASE("passing_bytes gathers every byte at or above the threshold, in bin order") {
  std::mt19937 rng(7U);
  std::size_t cases = 0;
  for (const std::size_t n : {0U, 1U, 15U, 16U, 17U, 63U, 64U, 65U, 130U, 1806U, 2100U, 4200U}) {
    for (const int levels : {1, 3, 60, 256}) {
      for (const int t : {0, 64, 200, 255}) {
        const auto v = row_of(n, levels, rng);
        const radar_extract::cfar::bin_span cols{n > 7 ? 3U : 0U, n > 7 ? n - 2 : n};
        std::vector<bin> want;
        for (std::size_t j = cols.first; j < cols.last; ++j)
          if (v[j] >= t) want.push_back({v[j], static_cast<std::uint32_t>(j)});
        for (const auto path : {simd::path::scalar, simd::path::vector, simd::path::best}) {
          std::vector<bin> bins(cols.size() + 1);
          std::vector<std::uint8_t> values(cols.size() + 1);
          const std::size_t got = ex::detail::passing_bytes(
              v.data(), cols, static_cast<std::uint8_t>(t), bins.data(), values.data(), path);
          CHECK_MESSAGE(same(bins, got, want),
                        "n = " << n << ", levels = " << levels << ", t = " << t);
          bool in_step = true;
          for (std::size_t i = 0; i < got; ++i) in_step = in_step && values[i] == bins[i].value;
          CHECK(in_step);
        }
        ++cases;
      }
    }
  }
  CHECK(cases == 12 * 4 * 4);
}
