// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <functional>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/is_comb_bound.hpp>

namespace detail = radar_extract::cfar::detail;

namespace {

/// The k-th largest byte of b[a, a + w), by sorting.
std::uint8_t kth_largest(const std::vector<std::uint8_t>& b, std::size_t a, std::size_t w,
                         std::size_t k) {
  std::vector<std::uint8_t> v(b.begin() + static_cast<std::ptrdiff_t>(a),
                              b.begin() + static_cast<std::ptrdiff_t>(a + w));
  std::sort(v.begin(), v.end(), std::greater<>());
  return v[k - 1];
}

}  // namespace

TEST_CASE("the IS comb bound never exceeds the k-th largest byte of a window") {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::uint8_t> b(700);
  // Oxford-like: runs of zeros between small values and sparse strong returns
  for (auto& v : b) {
    const double r = u(rng);
    v = static_cast<std::uint8_t>(r < 0.45 ? 0 : (r < 0.95 ? byte(rng) % 30 : byte(rng)));
  }
  std::size_t tight = 0;
  std::size_t total = 0;
  for (const std::size_t w : {50U, 40U, 13U}) {
    for (const std::size_t k : {1U, 2U, 7U, 12U, 13U}) {
      if (k > w) continue;
      const std::size_t starts = b.size() - w + 1;
      std::vector<std::uint8_t> out(b.size()), t1(b.size()), t2(b.size());
      detail::is_comb_bound(b.data(), starts, w, k, out.data(), t1.data(), t2.data());
      for (std::size_t a = 0; a < starts; ++a) {
        const std::uint8_t exact = kth_largest(b, a, w, k);
        INFO("w " << w << " k " << k << " a " << a);
        REQUIRE(out[a] <= exact);
        tight += out[a] == exact ? 1U : 0U;
        ++total;
      }
    }
  }
  // a bound that is always 0 would pass the check above: it must often be exact
  CHECK(tight * 3 > total);
}

TEST_CASE("the comb bound is exact for k = 1 (the window maximum)") {
  std::vector<std::uint8_t> b = {3, 9, 1, 0, 0, 7, 2, 200, 5, 4, 6, 1};
  const std::size_t w = 4;
  const std::size_t starts = b.size() - w + 1;
  std::vector<std::uint8_t> out(b.size()), t1(b.size()), t2(b.size());
  detail::is_comb_bound(b.data(), starts, w, 1, out.data(), t1.data(), t2.data());
  for (std::size_t a = 0; a < starts; ++a)
    CHECK(out[a] == *std::max_element(b.begin() + static_cast<std::ptrdiff_t>(a),
                                      b.begin() + static_cast<std::ptrdiff_t>(a + w)));
}
