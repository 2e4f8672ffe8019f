// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <radar_extract/cfar/cell_state.hpp>
#include <radar_extract/cfar/detail/count_below.hpp>
#include <radar_extract/detail/simd/batch.hpp>
#include <radar_extract/detail/simd/bytes.hpp>

namespace radar_extract::cfar::detail {

/// @brief Early decisions for the ranked (OS/TM) fast path on 8-bit scans. For a CUT of
/// level b: when the lowest rank of the estimate is known to lie at a level >= `from[b]`
/// (a lower bound the rank cursor keeps almost for free), the cell's state is `state[b]`
/// whatever the exact Z, so neither the exact rank nor the trimmed sum is needed.
/// `from[b] == 256` means "never decide early".
struct order_prescreen {
  std::array<std::uint16_t, 256> from{};  ///< smallest sufficient lower-bound level
  std::array<cell_state, 256> state{};    ///< the decision it implies
  /// `block_from[b] = max(from[0..b])`: one lower-bound level that decides every CUT of
  /// level <= b at once (a block of CUTs is screened with its strongest CUT's entry).
  std::array<std::uint16_t, 256> block_from{};
  bool uniform = false;                          ///< every early decision is `uniform_state`
  cell_state uniform_state = cell_state::clear;  ///< (when `uniform`)
};

/// Fills `p.block_from` from `p.from` (running maximum; 256 stays "never").
inline void set_block_from(order_prescreen& p) noexcept {
  std::uint16_t m = 0;
  for (std::size_t b = 0; b < 256; ++b) {
    m = std::max(m, p.from[b]);
    p.block_from[b] = m;
  }
}

/// Largest of the bytes [p, p + 16).
[[nodiscard]] inline std::uint8_t max_of_16(const std::uint8_t* p) noexcept {
  namespace simd = radar_extract::detail::simd;
  using bytes = simd::batch128<std::uint8_t>;
  if constexpr (bytes::size == 16) {
    return simd::reduce_max_u8(bytes::load_unaligned(p));
  } else {
    return *std::max_element(p, p + 16);
  }
}

/// CUTs screened together by block_decided().
inline constexpr std::size_t prescreen_block = 16;

/// True when the CUTs j0 .. j0 + 15 of the byte row `b` are all decided early by a `uniform`
/// pre-screen `p`, for windows inside the spans [j - reach, j + reach] and the estimate's
/// lowest rank `first`: the union of the spans holds at most `first` bytes below
/// `block_from` of the strongest CUT. Then every CUT's window (a subset of the union) has
/// at most `first` cells below its own `from` level (<= that entry), so its rank `first`
/// lies at or above it. Reads only [j0 - reach, j0 + 15 + reach].
[[nodiscard]] inline bool block_decided(const order_prescreen& p, const std::uint8_t* b,
                                        std::size_t j0, std::size_t reach,
                                        std::size_t first) noexcept {
  const std::uint16_t need = p.block_from[max_of_16(b + j0)];
  return need <= 255 && count_below(b + j0 - reach, 2 * reach + prescreen_block, need) <= first;
}

/// @brief block_decided() for the blocks of a row in order, the count of the last block's
/// span carried to the next: a count at a level at or above the next block's `block_from`
/// entry, slid by one block (16 bytes out, 16 in), bounds that block's own count, so when it is
/// at most `first` the block is decided without counting its span; else the span is counted at
/// the block's own level, which the next block may then slide. The same answers as
/// block_decided(), block for block.
class block_screen {
 public:
  /// The next block is not the one after the last screened (the carried count is dropped).
  void restart() noexcept { level_ = 0; }

  /// block_decided(p, b, j0, reach, first), after this screen saw the block at j0 - 16, or
  /// when it is new or restarted. Reads only [j0 - reach, j0 + 15 + reach] (the slid-out
  /// bytes were read for the previous block).
  [[nodiscard]] bool decided(const order_prescreen& p, const std::uint8_t* b, std::size_t j0,
                             std::size_t reach, std::size_t first) noexcept {
    const std::uint16_t need = p.block_from[max_of_16(b + j0)];
    if (need == 0 || need > 255) {
      level_ = 0;
      return need == 0;
    }
    const std::uint8_t* span = b + j0 - reach;
    if (level_ >= need) {
      count_ = count_ + count_below_16(span + 2 * reach, level_) -
               count_below_16(span - prescreen_block, level_);
      if (count_ <= first) return true;
    }
    level_ = need;
    count_ = count_below(span, 2 * reach + prescreen_block, need);
    return count_ <= first;
  }

 private:
  std::size_t level_ = 0;  ///< the level of `count_` (0: none carried)
  std::size_t count_ = 0;  ///< bytes below level_ in the last screened block's span
};

/// Levels gained per rank by the level of a rank of the sorted window, as screen_rank()
/// counts them: measured on Oxford rows the rank's level rises ~0.5 level per rank (ranks 30
/// to 69 span ~20 levels of 1 dB), less a fitted ~0.125 for the exact path, whose down walk
/// covers the ranks [first, r) and whose upper bracket end counts them at v[x_r], both larger
/// for a higher r. 0.375 lies inside the band (0.334, 0.4] that picks rank 57 for TM F1
/// (62 at 0.425 and above, 54 at 0.325 and below); 57 against 62 is 7 % fewer instructions
/// on the paper row (docs/performance.md). Only the speed depends on it, never a decision.
inline constexpr double levels_per_rank = 0.375;

/// The rank r in [first, last) whose level the trimmed-mean pre-screen bounds: every rank
/// from r to last - 1 lies at or above it, so Z >= v[level] * (last - r) / (last - first).
/// A higher rank sits on a higher level (about levels_per_rank each) but the factor costs
/// levels of the table `v` (the shift that makes v[c + shift] >= v[c] / factor at mid
/// scale); the rank with the best expected net gain is taken, `first` when none gains.
[[nodiscard]] inline std::size_t screen_rank(const std::array<double, 256>& v, std::size_t first,
                                             std::size_t last) noexcept {
  if (last <= first + 1 || !(v[128] > 0.0)) return first;
  const double terms = static_cast<double>(last - first);
  std::size_t best = first;
  double gain = 0.0;
  for (std::size_t r = first + 1; r < last; ++r) {
    const double need = v[128] * terms / static_cast<double>(last - r);
    std::size_t shift = 0;
    while (128 + shift < 255 && v[128 + shift] < need) ++shift;
    const double g = levels_per_rank * static_cast<double>(r - first) - static_cast<double>(shift);
    if (g > gain) {
      gain = g;
      best = r;
    }
  }
  return best;
}

/// Builds the pre-screen for a `MonotoneRule` (cfar/concepts.hpp) and level powers `v`
/// (non-decreasing), for a clutter estimate that is the mean of `terms` values in [0, 255]
/// of which at least `above` (default: all) lie at levels >= c, so that Z >= v[c] * above /
/// terms. With `terms == 1` (OS) Z is exactly a table value. Otherwise (TM) the computed mean
/// of values in [v[lo], v[hi]], in any summation order, lies within a relative
/// `(terms + 2) * 2^-52` of that interval (non-negative terms), so each level's interval is
/// widened by it (and by two more ulps for the product with above / terms); a table with
/// negative values gets no early decisions for TM.
template <class Rule>
[[nodiscard]] order_prescreen make_order_prescreen(const Rule& rule,
                                                   const std::array<double, 256>& v,
                                                   std::size_t terms, std::size_t above = 0) {
  order_prescreen p;
  double rel = 0.0;
  double part = 1.0;  // above / terms
  if (above != 0 && above < terms) {
    part = static_cast<double>(above) / static_cast<double>(terms);
    rel = 0x1p-51;
  }
  if (terms > 1) {
    rel += static_cast<double>(terms + 2) * 0x1p-52;
    if (!(v[0] >= 0.0) || !std::isfinite(v[255]) || !(rel < 1e-3)) {
      p.from.fill(256);
      p.block_from.fill(256);
      p.state.fill(cell_state::clear);
      return p;
    }
  }
  const auto lower = [&](std::size_t c) { return v[c] * part * (1.0 - rel); };
  const double top = v[255] * (1.0 + rel);
  for (std::size_t b = 0; b < 256; ++b) {
    const double cut = v[b];
    const cell_state s = rule.decide(cut, top);
    p.state[b] = s;
    if (rule.decide(cut, lower(255)) != s) {
      p.from[b] = 256;
      continue;
    }
    // smallest c whose lower end already gives s (a monotone predicate in c)
    std::size_t lo = 0;
    std::size_t hi = 255;
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (rule.decide(cut, lower(mid)) == s) {
        hi = mid;
      } else {
        lo = mid + 1;
      }
    }
    p.from[b] = static_cast<std::uint16_t>(lo);
  }
  set_block_from(p);
  bool seen = false;
  p.uniform = true;
  for (std::size_t b = 0; b < 256; ++b) {
    if (p.from[b] > 255) continue;
    if (!seen) p.uniform_state = p.state[b];
    seen = true;
    p.uniform = p.uniform && p.state[b] == p.uniform_state;
  }
  return p;
}

}  // namespace radar_extract::cfar::detail
