// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/decide_linear.hpp>

namespace cfar = radar_extract::cfar;
namespace detail = radar_extract::cfar::detail;

namespace {

constexpr double tol = 1e-10;
constexpr auto handed_back = static_cast<cfar::cell_state>(7);  // marks per-cell calls

struct plain {
  double s;
  bool near;
  cfar::cell_state state;
};

// The per-cell definition (the detector's decide_checked with an exact Z).
plain decide_plain(const cfar::linear_form& r, bool offset, double cut, double z) {
  const double s = offset ? r.scale * z + r.offset : r.scale * z;
  const bool near = std::abs(cut - s) <= tol * std::max(std::abs(cut), std::abs(s));
  cfar::cell_state st = cut > s ? cfar::cell_state::detected : cfar::cell_state::clear;
  if (offset && r.skip_below_offset && cut < r.offset) st = cfar::cell_state::skipped;
  return {s, near, st};
}

// Cuts and Zs with exact ties, near ties, NaN, infinities, zeros and values about the offset.
void make_cells(std::size_t n, const cfar::linear_form& r, std::uint32_t seed,
                std::vector<double>& cut, std::vector<double>& z) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> e(-3.0, 12.0);
  std::uniform_int_distribution<int> kind(0, 12);
  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  cut.assign(n, 0.0);
  z.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    z[i] = std::pow(10.0, e(rng));
    const double s = r.scale * z[i] + r.offset;
    switch (kind(rng)) {
      case 0:  // exact tie
        cut[i] = s;
        break;
      case 1:  // near tie above
        cut[i] = s * (1.0 + 3e-11);
        break;
      case 2:  // near tie below
        cut[i] = s * (1.0 - 3e-11);
        break;
      case 3:
        cut[i] = kind(rng) < 6 ? nan : -nan;
        break;
      case 4:
        z[i] = nan;
        break;
      case 5:
        cut[i] = kind(rng) < 6 ? inf : -inf;
        break;
      case 6:
        z[i] = kind(rng) < 6 ? inf : 0.0;
        break;
      case 7:
      case 8:  // S = CUT = inf: not a near tie (inf - inf is NaN), and not detected
        z[i] = inf;
        cut[i] = inf;
        break;
        cut[i] = r.offset * (kind(rng) < 6 ? 0.5 : 1.0);
        break;
      default:
        cut[i] = std::pow(10.0, e(rng)) * r.scale;
        break;
    }
  }
}

template <bool Offset>
void check_rule(const cfar::linear_form& r) {
  for (const std::size_t n : {0U, 1U, 3U, 4U, 5U, 7U, 8U, 9U, 15U, 16U, 17U, 203U, 1000U}) {
    std::vector<double> cut, z;
    make_cells(n, r, static_cast<std::uint32_t>(n + 17U), cut, z);
    std::vector<cfar::cell_state> st(n, cfar::cell_state::clear);
    std::vector<int> calls(n, 0);
    detail::decide_linear<Offset>(r, cut.data(), z.data(), n, tol, st.data(), [&](std::size_t i) {
      ++calls[i];
      st[i] = handed_back;
    });
    std::size_t near_count = 0, fast_count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const plain p = decide_plain(r, Offset, cut[i], z[i]);
      CAPTURE(i);
      CAPTURE(cut[i]);
      CAPTURE(z[i]);
      CHECK(calls[i] <= 1);
      if (p.near) {
        ++near_count;
        CHECK(st[i] == handed_back);  // a near tie is never decided by the fast loop
      } else if (st[i] != handed_back) {
        ++fast_count;
        CHECK(st[i] == p.state);
      }
    }
    if (n >= 203) {
      CHECK(near_count > 0);
      CHECK(fast_count > 0);
    }
  }
}

}  // namespace

TEST_CASE("decide_linear equals the per-cell decision and hands back every near tie") {
  SUBCASE("scaled") { check_rule<false>({55.0, 0.0, false}); }
  SUBCASE("affine") { check_rule<true>({12.5, 6.7e7, false}); }
  SUBCASE("affine, skip below the offset") { check_rule<true>({12.5, 6.7e7, true}); }
  SUBCASE("affine, zero offset with skip") { check_rule<true>({2.0, 0.0, true}); }
}
