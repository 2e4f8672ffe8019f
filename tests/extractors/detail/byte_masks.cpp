// SPDX-License-Identifier: BSD-3-Clause
// at_least_masks and pivot_masks against a plain per-byte compare, on both paths (the AVX2
// kernels where the CPU has AVX2, the batch loop), with bytes at and around the threshold.
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/extractors/detail/byte_masks.hpp>

namespace ex = radar_extract::extractors;
namespace simd = radar_extract::detail::simd;

TEST_CASE("at_least_masks and pivot_masks give a plain compare's bits on both paths") {
  std::mt19937 rng(29U);
  std::size_t cases = 0;
  std::size_t failures = 0;
  for (const std::size_t m : {1U, 17U, 63U, 64U, 65U, 127U, 128U, 200U, 1806U}) {
    for (const int t : {0, 1, 64, 65, 200, 255}) {
      // bytes in [t - 2, t + 2] half of the time: equal to the threshold often
      std::uniform_int_distribution<int> near(t - 2, t + 2);
      std::uniform_int_distribution<int> any(0, 255);
      const std::size_t words = (m + 63) / 64;
      std::vector<std::uint8_t> v(words * 64);
      for (auto& b : v) {
        const int x = rng() % 2 == 0 ? near(rng) : any(rng);
        b = static_cast<std::uint8_t>(x < 0 ? 0 : x > 255 ? 255 : x);
      }
      const auto th = static_cast<std::uint8_t>(t);
      for (const auto path : {simd::path::vector, simd::path::best}) {
        std::vector<std::uint64_t> at_least(words);
        std::vector<std::uint64_t> below(words);
        std::vector<std::uint64_t> above(words);
        ex::detail::at_least_masks(v.data(), m / 64, th, at_least.data(), path);
        ex::detail::pivot_masks(v.data(), m, th, below.data(), above.data(), path);
        bool ok = true;
        for (std::size_t i = 0; i < words * 64; ++i) {
          const std::uint64_t bit = std::uint64_t{1} << (i % 64);
          const bool inside = i < m;
          if (i < m / 64 * 64) ok = ok && ((at_least[i / 64] & bit) != 0) == (v[i] >= th);
          ok = ok && ((below[i / 64] & bit) != 0) == (inside && v[i] <= th);
          ok = ok && ((above[i / 64] & bit) != 0) == (inside && v[i] >= th);
        }
        if (!ok) MESSAGE("m = " << m << ", t = " << t);
        failures += ok ? 0U : 1U;
        ++cases;
      }
    }
  }
  CHECK(failures == 0);
  CHECK(cases == 9 * 6 * 2);
}
