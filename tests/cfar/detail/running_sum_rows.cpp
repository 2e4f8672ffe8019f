// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/detail/running_sum_rows.hpp>
#include <radar_extract/cfar/linear_form.hpp>

namespace cfar = radar_extract::cfar;
namespace detail = radar_extract::cfar::detail;
namespace simd = radar_extract::detail::simd;

namespace {

constexpr std::size_t rows = detail::sum_rows;

// The byte law of the rows below: 10^(b/20), or with `square` 10^(b/10) (25 decades: a
// byte of 255 leaves a rounding residue larger than a weak window's whole sum).
const std::array<double, 256>& law_table(bool square = false) {
  static const auto make = [](double decibels_per_decade) {
    std::array<double, 256> v{};
    for (int b = 0; b < 256; ++b)
      v[static_cast<std::size_t>(b)] = std::pow(10.0, b / decibels_per_decade);
    return v;
  };
  static const std::array<double, 256> linear = make(20.0);
  static const std::array<double, 256> squared = make(10.0);
  return square ? squared : linear;
}

// Rows of bytes with long flat stretches (exact ties with integer T), steps and isolated peaks;
// with `spikes`, weak rows (bytes 0-20) with rare bytes of 255, whose rounding residue leaves
// the running sums far from the exact ones (negative too) once they have left the window.
std::array<std::vector<std::uint8_t>, rows> make_bytes(std::size_t bins, std::uint32_t seed,
                                                       bool spikes = false) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, spikes ? 20 : 255);
  std::uniform_int_distribution<int> kind(0, spikes ? 40 : 9);
  std::array<std::vector<std::uint8_t>, rows> levels;
  for (auto& row : levels) {
    row.resize(bins);
    int level = byte(rng);
    for (std::size_t j = 0; j < bins; ++j) {
      const int k = kind(rng);
      if (k == 0) level = byte(rng);                                  // a step
      int b = k == 1 ? std::min(255, level + byte(rng) / 4) : level;  // a peak
      if (spikes && k == 2) b = 255;
      row[j] = static_cast<std::uint8_t>(b);
    }
  }
  return levels;
}

// Their power through the law.
std::array<std::vector<double>, rows> power_of(
    const std::array<std::vector<std::uint8_t>, rows>& levels, const std::array<double, 256>& law) {
  std::array<std::vector<double>, rows> p;
  for (std::size_t r = 0; r < rows; ++r)
    for (const std::uint8_t b : levels[r]) p[r].push_back(law[b]);
  return p;
}

struct setup {
  std::size_t guard;
  std::size_t cells;
  cfar::linear_form rule;
};

// The per-row bits of running_sum_rows: detected and skipped, one bit per row.
struct row_masks {
  std::vector<detail::row_bits> detected;
  std::vector<detail::row_bits> skipped;
  std::size_t negative_sums = 0;  ///< cells whose combined running sums are below 0
};

// The definition per row: the authors' running sums, Z = combine / divisor, rule.decide.
template <cfar::half_sums Combine>
row_masks plain_masks(const std::array<std::vector<double>, rows>& p, std::size_t first,
                      std::size_t last, const setup& s, double divisor) {
  const std::size_t g = s.guard;
  const std::size_t n = s.cells;
  row_masks masks{std::vector<detail::row_bits>(last - first, 0),
                  std::vector<detail::row_bits>(last - first, 0)};
  for (std::size_t r = 0; r < rows; ++r) {
    double lag = 0.0;
    double lead = 0.0;
    const std::size_t j0 = first - 1;
    for (std::size_t i = j0 - g - n; i < j0 - g; ++i) lag += p[r][i];
    for (std::size_t i = j0 + g + 1; i <= j0 + g + n; ++i) lead += p[r][i];
    const auto bit = static_cast<detail::row_bits>(1U << r);
    for (std::size_t j = first; j < last; ++j) {
      lag = lag + p[r][j - g - 1] - p[r][j - g - n - 1];
      lead = lead + p[r][j + g + n] - p[r][j + g];
      const double c = Combine == cfar::half_sums::added     ? lag + lead
                       : Combine == cfar::half_sums::greater ? std::max(lag, lead)
                                                             : std::min(lag, lead);
      if (c < 0.0) ++masks.negative_sums;
      const double z = c / divisor;
      const double cut = p[r][j];
      if (s.rule.skip_below_offset && cut < s.rule.offset) {
        masks.skipped[j - first] = static_cast<detail::row_bits>(masks.skipped[j - first] | bit);
      } else if (cut > s.rule.scale * z + s.rule.offset) {
        masks.detected[j - first] = static_cast<detail::row_bits>(masks.detected[j - first] | bit);
      }
    }
  }
  return masks;
}

template <cfar::half_sums Combine>
void check(const setup& s, std::size_t halves, std::uint32_t seed, bool spikes = false) {
  const auto divisor = static_cast<double>(halves * s.cells);  // 2N (CA) or N (GO, SO)
  const std::size_t bins = 700;
  const auto levels = make_bytes(bins, seed, spikes);
  const std::array<double, 256>& law = law_table(spikes);
  const auto p = power_of(levels, law);
  const std::size_t reach = s.guard + s.cells;
  const std::size_t first = reach + 1 + 3;
  const std::size_t last = bins - reach - 5;
  const std::size_t lo = first - 1 - reach;
  std::vector<double> q(rows * bins);
  for (std::size_t j = 0; j < bins; ++j)
    for (std::size_t r = 0; r < rows; ++r) q[rows * j + r] = p[r][j];
  const auto expected = plain_masks<Combine>(p, first, last, s, divisor);
  if (spikes) CHECK(expected.negative_sums > 0);
  // (path, AVX-512 allowed): best without AVX-512 is the AVX2 variant on an AVX-512 CPU
  const std::array<std::pair<simd::path, bool>, 4> variants{{{simd::path::scalar, true},
                                                             {simd::path::vector, true},
                                                             {simd::path::best, false},
                                                             {simd::path::best, true}}};
  // The rows' bytes interleaved as q, which the kernel may make its entering lead bins from.
  std::array<const std::uint8_t*, rows> in{};
  for (std::size_t r = 0; r < rows; ++r) in[r] = levels[r].data();
  std::vector<std::uint8_t> bytes(rows * bins);
  detail::interleave_bytes(in, 0, bins, bytes.data());
  for (std::size_t j = 0; j < bins; ++j)
    for (std::size_t r = 0; r < rows; ++r) REQUIRE(bytes[rows * j + r] == levels[r][j]);
  // With q made, and with the steps' entering lead bins (first + reach on) left to the call,
  // which makes them from the bytes.
  const std::size_t made = first + reach;
  // The bracket (AVX-512 and AVX2 bodies; the others keep the band test) is proven for the
  // law's table.
  const detail::sum_rows_form plain_form{s.guard, s.cells, s.rule.scale / divisor, s.rule.offset};
  const detail::sum_rows_form bracket_form =
      detail::with_bracket(plain_form, law.data(), law.size(), bins, s.rule.scale, divisor);
  REQUIRE(bracket_form.bracket);
  for (std::size_t run = 0; run < 4 * variants.size(); ++run) {
    const simd::path path = variants[run % variants.size()].first;
    const bool avx512 = variants[run % variants.size()].second;
    const bool from_bytes = (run / variants.size()) % 2 == 1;  // (no structured binding: CAPTURE)
    const bool bracket = run >= 2 * variants.size();
    CAPTURE(static_cast<int>(path));
    CAPTURE(avx512);
    CAPTURE(from_bytes);
    CAPTURE(bracket);
    std::vector<double> q_in = q;
    detail::level_source later;
    if (from_bytes) {
      std::fill(q_in.begin() + static_cast<std::ptrdiff_t>(rows * made),
                q_in.begin() + static_cast<std::ptrdiff_t>(rows * (last + reach)), -1.0);
      later = {law.data(), bytes.data() + rows * first};
    }
    std::array<double, rows> lag{};
    std::array<double, rows> lead{};
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t i = lo; i < lo + s.cells; ++i) lag[r] += p[r][i];
      for (std::size_t i = first + s.guard; i < first + s.guard + s.cells; ++i) lead[r] += p[r][i];
    }
    const detail::sum_rows_form form = bracket ? bracket_form : plain_form;
    row_masks masks{
        std::vector<detail::row_bits>(last - first, 0xFF),
        std::vector<detail::row_bits>(last - first, s.rule.skip_below_offset ? 0xFF : 0)};
    std::size_t exact_calls = 0;
    const auto exact = [&](std::size_t i, std::size_t r, double lag_sum, double lead_sum) {
      ++exact_calls;
      const double c = Combine == cfar::half_sums::added     ? lag_sum + lead_sum
                       : Combine == cfar::half_sums::greater ? std::max(lag_sum, lead_sum)
                                                             : std::min(lag_sum, lead_sum);
      const double cut = p[r][first + i];
      if (s.rule.skip_below_offset && cut < s.rule.offset) return cfar::cell_state::skipped;
      return cut > s.rule.scale * (c / divisor) + s.rule.offset ? cfar::cell_state::detected
                                                                : cfar::cell_state::clear;
    };
    constexpr bool skip = true;
    if (s.rule.skip_below_offset) {
      detail::running_sum_rows<Combine, skip>(q_in.data() + rows * first, last - first, form, lag,
                                              lead, masks.detected.data(), masks.skipped.data(),
                                              exact, path, avx512, later);
    } else {
      detail::running_sum_rows<Combine, !skip>(q_in.data() + rows * first, last - first, form, lag,
                                               lead, masks.detected.data(), masks.skipped.data(),
                                               exact, path, avx512, later);
    }
    REQUIRE(q_in == q);  // every entering bin made, as the law gives it
    std::size_t detected = 0;
    for (std::size_t i = 0; i < masks.detected.size(); ++i) {
      CAPTURE(i);
      REQUIRE(masks.detected[i] == expected.detected[i]);
      REQUIRE(masks.skipped[i] == expected.skipped[i]);
      detected += static_cast<std::size_t>(std::popcount(static_cast<unsigned>(masks.detected[i])));
    }
    CHECK(detected > 0);
    if (s.rule.scale == 1.0 && !spikes) CHECK(exact_calls > 0);  // flat stretches: CUT ~ Z
    std::vector<cfar::cell_state> st(masks.detected.size());
    const detail::row_bits* skipped = s.rule.skip_below_offset ? masks.skipped.data() : nullptr;
    for (std::size_t r = 0; r < rows; ++r) {
      detail::states_of_row(masks.detected.data(), skipped, st.size(), r, st.data());
      for (std::size_t i = 0; i < st.size(); ++i) {
        const auto want = (masks.skipped[i] >> r) & 1U    ? cfar::cell_state::skipped
                          : (masks.detected[i] >> r) & 1U ? cfar::cell_state::detected
                                                          : cfar::cell_state::clear;
        REQUIRE(st[i] == want);
      }
    }
  }
}

}  // namespace

TEST_CASE(
    "running_sum_rows decides as the per-row running sums with the exact "
    "division") {
  // T = 1: on flat stretches S is within rounding of the CUT (near ties)
  const setup ca{2, 4, {1.0, 0.0, false}};
  const setup wide{3, 20, {3.0, 0.0, false}};
  const setup bfar{1, 8, {2.0, 300.0, true}};
  const setup bfar_paper{1, 8, {2.0, 300.0, false}};
  for (std::uint32_t seed : {1U, 2U, 3U}) {
    CAPTURE(seed);
    check<cfar::half_sums::added>(ca, 2, seed);
    check<cfar::half_sums::added>(wide, 2, seed);
    check<cfar::half_sums::smaller>(ca, 1, seed);
    check<cfar::half_sums::greater>(ca, 1, seed);
    check<cfar::half_sums::smaller>(wide, 1, seed);
    check<cfar::half_sums::added>(bfar, 2, seed);
    check<cfar::half_sums::added>(bfar_paper, 2, seed);
    constexpr bool spikes = true;
    check<cfar::half_sums::added>(ca, 2, seed, spikes);
    check<cfar::half_sums::smaller>(ca, 1, seed, spikes);
    check<cfar::half_sums::greater>(wide, 1, seed, spikes);
    check<cfar::half_sums::added>(bfar, 2, seed, spikes);
  }
}

TEST_CASE("with_bracket is set only where its proof holds") {
  const detail::sum_rows_form plain{5, 50, 35.0 / 100.0, 0.0};
  std::array<double, 256> table = law_table();
  const auto form = [&](double scale, double offset) {
    detail::sum_rows_form f = plain;
    f.factor = scale / 100.0;
    f.offset = offset;
    return detail::with_bracket(f, table.data(), table.size(), 4000, scale, 100.0);
  };
  const detail::sum_rows_form ok = form(35.0, 0.0);
  REQUIRE(ok.bracket);
  CHECK(ok.low < ok.factor);
  CHECK(ok.high > ok.factor);
  CHECK(ok.high / ok.low - 1.0 == doctest::Approx(2.0 * detail::bracket_width).epsilon(1e-6));
  CHECK(form(-2.0, 5.0).bracket);       // any sign of T and b
  CHECK_FALSE(form(0.0, 0.0).bracket);  // T = 0
  CHECK_FALSE(form(35.0, std::numeric_limits<double>::infinity()).bracket);
  table[7] = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(form(35.0, 0.0).bracket);
  table = law_table();
  table[0] = 1e-290;  // sums could leave the normal range once divided and scaled
  CHECK_FALSE(form(1e-10, 0.0).bracket);
  table = law_table();
  table[255] = 1e300;  // sums could overflow
  CHECK_FALSE(form(35.0, 0.0).bracket);
  table.fill(0.0);  // every sum is exactly 0
  CHECK(form(35.0, 0.0).bracket);
}
