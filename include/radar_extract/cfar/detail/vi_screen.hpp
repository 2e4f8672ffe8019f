// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// VI-CFAR's pre-screen. Whatever the switch decides (CA mean, GO max, SO min, one half), VI's
// Z is >= min(lag, lead) / w, the smaller half mean. With a rule whose threshold S(Z) does not
// decrease with Z (S = T*Z (+ b), T >= 0), a CUT at or below S(min/w) is not detected, so its
// state is known without the sums of squares or the switch.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <radar_extract/cfar/detail/is_screen.hpp>
#include <radar_extract/detail/simd/batch.hpp>
#include <radar_extract/detail/simd/bits.hpp>
#include <radar_extract/detail/simd/bytes.hpp>

namespace radar_extract::cfar::detail {

/// Relative margin by which the screen's lower bound is lowered below the computed smaller
/// half mean. The fast window sums (each value passes through at most w additions) and any
/// plain summation of the references (at most 2w, e.g. the paper's mean of all 2w cells)
/// are within a relative (2w + 2) * 2^-53 of the exact sums for non-negative values;
/// the division, the scaling and the margin's own product add a few roundings. 1e-9 is
/// far above that for any window of fewer than ~10^6 cells, and grows with w beyond.
[[nodiscard]] inline double vi_screen_margin(std::size_t w) noexcept {
  return 1e-9 + 8.0 * (static_cast<double>(w) + 4.0) * 0x1p-53;
}

/// Smallest and largest of x[0, n), n > 0; `ok` is false if any x[i] is NaN.
struct value_range {
  double min = 0.0;
  double max = 0.0;
  bool ok = false;
};
[[nodiscard]] inline value_range range_of(const double* x, std::size_t n) noexcept {
  using batch = radar_extract::detail::simd::batch<double>;
  constexpr std::size_t bw = batch::size;
  value_range r{x[0], x[0], true};
  std::size_t i = 0;
  if (n >= bw) {
    batch lo = batch::load_unaligned(x);
    batch hi = lo;
    auto nan = xsimd::isnan(lo);  // (xsimd 8.1 on AVX: v != v is an ordered test, false for NaN)
    for (; i + bw <= n; i += bw) {
      const batch v = batch::load_unaligned(x + i);
      lo = xsimd::min(lo, v);
      hi = xsimd::max(hi, v);
      nan = nan || xsimd::isnan(v);
    }
    alignas(64) double l[bw];
    alignas(64) double h[bw];
    lo.store_aligned(l);
    hi.store_aligned(h);
    for (std::size_t k = 0; k < bw; ++k) {
      r.min = std::min(r.min, l[k]);
      r.max = std::max(r.max, h[k]);
    }
    r.ok = !xsimd::any(nan);
  }
  for (; i < n; ++i) {
    r.ok = r.ok && x[i] == x[i];
    r.min = std::min(r.min, x[i]);
    r.max = std::max(r.max, x[i]);
  }
  return r;
}

/// @brief The inputs of vi_screen() for `count` CUTs: the split window sums of each CUT's
/// lag window (lag_suffix[i] + lag_prefix[i]) and lead window (lead_suffix[i] +
/// lead_prefix[i]), its power cut[i], and the bound rule S = scale * Z (+ offset).
struct vi_screen_input {
  const double* lag_suffix;
  const double* lag_prefix;
  const double* lead_suffix;
  const double* lead_prefix;
  const double* cut;
  std::size_t count;
  double bound_scale;  ///< (1 - margin) / w: min(lag, lead) * bound_scale <= the exact Z
  double scale;
  double offset;  ///< (used with `Offset`)
};

/// The screen over `in.count` CUTs, for non-negative values (no NaN). zb = min(lag, lead) *
/// bound_scale is a lower bound of the exact Z. Where cut[i] <= scale*zb (+ offset) (and,
/// if `Check`, both sums are finite), z[i] = zb: the decision at zb is the exact one (not
/// detected; skipped or clear as the rule says). Every other CUT gets bit i of `need` (words
/// of 64 CUTs, ceil(count / 64) of them) and z[i] is to be computed. Returns whether any bit
/// is set. Without `Check` the caller guarantees finite sums (e.g. 2w times the largest value
/// is finite). Without `StoreBound` z is not written (the caller knows the screened CUTs'
/// state).
template <bool Offset, bool Check, bool StoreBound = true>
inline bool vi_screen(const vi_screen_input& in, double* z, std::uint64_t* need) noexcept {
  const double* sl = in.lag_suffix;  // (short names in the kernel)
  const double* pl = in.lag_prefix;
  const double* sr = in.lead_suffix;
  const double* pr = in.lead_prefix;
  const double* cut = in.cut;
  const std::size_t count = in.count;
  const double bound_scale = in.bound_scale;
  const double scale = in.scale;
  const double offset = in.offset;
  namespace simd = radar_extract::detail::simd;
  using batch = simd::batch<double>;
  constexpr std::size_t bw = batch::size;
  static_assert(64 % bw == 0);
  constexpr double top = std::numeric_limits<double>::max();
  std::uint64_t any = 0;
  std::uint64_t word = 0;
  std::size_t i = 0;
  const batch c(bound_scale);
  const batch k(scale);
  const batch b(offset);
  const batch big(top);
  // bw CUTs -> bw bits of the word (a set bit: not settled)
  const auto lanes = [&](std::size_t at) {
    const batch lag = batch::load_unaligned(sl + at) + batch::load_unaligned(pl + at);
    const batch lead = batch::load_unaligned(sr + at) + batch::load_unaligned(pr + at);
    const batch zb = xsimd::min(lag, lead) * c;
    batch s = k * zb;
    if constexpr (Offset) s = s + b;
    if constexpr (StoreBound) zb.store_unaligned(z + at);
    auto fine = batch::load_unaligned(cut + at) <= s;
    if constexpr (Check) fine = fine && (xsimd::max(lag, lead) <= big);
    return simd::bits(!fine);
  };
  for (; i + 64 <= count; i += 64) {  // one word of flags per 64 CUTs
    std::uint64_t bits = 0;
    for (std::size_t t = 0; t < 64; t += bw) bits |= lanes(i + t) << t;
    need[i / 64] = bits;
    any |= bits;
  }
  for (; i + bw <= count; i += bw) word |= lanes(i) << (i % 64);
  for (; i < count; ++i) {
    const double lag = sl[i] + pl[i];
    const double lead = sr[i] + pr[i];
    const double zb = std::min(lag, lead) * bound_scale;
    double s = scale * zb;
    if constexpr (Offset) s = s + offset;
    if constexpr (StoreBound) z[i] = zb;
    bool fine = cut[i] <= s;
    if constexpr (Check) fine = fine && std::max(lag, lead) <= top;
    word |= static_cast<std::uint64_t>(fine ? 0U : 1U) << (i % 64);
    if (i % 64 == 63) {
      need[i / 64] = word;
      any |= word;
      word = 0;
    }
  }
  if (count % 64 != 0) {
    need[count / 64] = word;
    any |= word;
  }
  return any != 0;
}

/// VI's byte screen: bit i of `need` (words of 64 CUTs) is set for every CUT whose byte
/// cut[i] is not reached (form r) by the smaller of its halves' largest bytes, min(high_lag[i],
/// high_lead[i]); returns whether any is. Sixteen CUTs per SSE2 step, the same test per CUT
/// in the tail.
inline bool smaller_reach_flags(const std::uint8_t* cut, const std::uint8_t* high_lag,
                                const std::uint8_t* high_lead, std::size_t count, const is_reach& r,
                                std::uint64_t* need) noexcept {
  namespace simd = radar_extract::detail::simd;
  using bytes = simd::batch<std::uint8_t>;
  constexpr std::size_t bw = bytes::size;
  static_assert(64 % bw == 0);
  std::fill(need, need + (count + 63) / 64, std::uint64_t{0});
  std::uint64_t any = 0;
  std::size_t i = 0;
  const reach_batch reach(r);
  for (; i + bw <= count; i += bw) {
    const bytes m =
        simd::min_u8(bytes::load_unaligned(high_lag + i), bytes::load_unaligned(high_lead + i));
    const std::uint64_t open = simd::bits(!reach(m, bytes::load_unaligned(cut + i)));
    need[i / 64] |= open << (i % 64);
    any |= open;
  }
  for (; i < count; ++i) {
    if (r.reaches(std::min(high_lag[i], high_lead[i]), cut[i])) continue;
    need[i / 64] |= std::uint64_t{1} << (i % 64);
    any = 1;
  }
  return any != 0;
}

/// @brief Sums of squares of windows of n values over [lo, hi), computed per block of n on
/// first use (the few CUTs the screen leaves need only the blocks around them). A window at a
/// is the suffix of a's block plus, unless a starts a block, the prefix of the next block up
/// to a + n - 1: positive terms only, like the plain sums. `suf` needs indices [lo, hi), `pre`
/// [lo, hi], `done` one flag per block.
class lazy_square_sums {
 public:
  lazy_square_sums(const double* x, std::size_t lo, std::size_t hi, std::size_t n, double* suf,
                   double* pre, std::uint8_t* done) noexcept
      : x_(x), lo_(lo), hi_(hi), n_(n), suf_(suf), pre_(pre), done_(done) {
    std::fill(done, done + (hi - lo + n - 1) / n, std::uint8_t{0});
  }
  /// Sum of x[a .. a+n-1]^2; lo <= a, a + n <= hi.
  [[nodiscard]] double window(std::size_t a) noexcept {
    const std::size_t k = (a - lo_) / n_;
    ensure(k);
    if (a == lo_ + k * n_) return suf_[a];
    ensure(k + 1);
    return suf_[a] + pre_[a + n_];
  }

 private:
  void ensure(std::size_t k) noexcept {
    if (done_[k] != 0) return;
    done_[k] = 1;
    const std::size_t b = lo_ + k * n_;
    const std::size_t e = std::min(b + n_, hi_);
    double rp = 0.0;
    double rs = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      pre_[i] = rp;
      rp += x_[i] * x_[i];
    }
    if (e == hi_) pre_[e] = rp;  // the last (maybe partial) block's whole prefix
    for (std::size_t i = e; i-- > b;) {
      rs += x_[i] * x_[i];
      suf_[i] = rs;
    }
  }
  const double* x_;
  std::size_t lo_;
  std::size_t hi_;
  std::size_t n_;
  double* suf_;
  double* pre_;
  std::uint8_t* done_;
};

}  // namespace radar_extract::cfar::detail
