// SPDX-License-Identifier: BSD-3-Clause
// byte_group_maxima's AVX2 (path::best) and batch (path::vector) loops against a plain loop of
// each group's per-lane maxima (lane j: the group's bytes at j mod lanes) and their maximum.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/extractors/detail/byte_group_maxima.hpp>

namespace ex = radar_extract::extractors;
namespace simd = radar_extract::detail::simd;

TEST_CASE("byte_group_maxima stores and returns the plain per-lane maxima on both paths") {
  constexpr std::size_t w = simd::lanes<std::uint8_t>;
  constexpr std::size_t group = ex::detail::byte_group;
  std::mt19937 rng(27U);
  for (const std::size_t groups : {0U, 1U, 2U, 3U, 29U, 70U}) {
    for (const int top : {0, 1, 90, 255}) {
      std::uniform_int_distribution<int> byte(0, top);
      std::vector<std::uint8_t> row(groups * group + 5);  // +5: the loops stop at whole groups
      for (auto& b : row) b = static_cast<std::uint8_t>(byte(rng));
      if (!row.empty()) row.back() = 255;
      std::vector<std::uint8_t> want(groups * w, 0);
      std::vector<std::uint8_t> want_all(w, 0);
      for (std::size_t i = 0; i < groups * group; ++i) {
        auto& at = want[(i / group) * w + i % w];
        at = std::max(at, row[i]);
        want_all[i % w] = std::max(want_all[i % w], row[i]);
      }
      for (const auto path : {simd::path::vector, simd::path::best}) {
        std::vector<std::uint8_t> gmax(groups * w, 7);
        const auto m =
            ex::detail::byte_group_maxima(row.data(), groups, gmax.data(), row.data(), path);
        CHECK_MESSAGE(gmax == want, "groups = " << groups << ", top = " << top);
        alignas(64) std::uint8_t all[w];
        m.store_aligned(all);
        CHECK(std::vector<std::uint8_t>(all, all + w) == want_all);
      }
    }
  }
}
