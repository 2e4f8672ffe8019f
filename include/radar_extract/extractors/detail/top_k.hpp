// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include <radar_extract/cfar/range_gate.hpp>
#include <radar_extract/extractors/detail/simd.hpp>

namespace radar_extract::extractors::detail {

/// One selected bin of a row.
template <class Sample>
struct ranked_bin {
  Sample value;
  std::uint32_t bin;
};

/// The k strongest bins of `row` in `cols` passing `passes`, best first by (value desc, bin
/// asc): the nearer bin wins a tie. For 8-bit rows `byte_floor` is the smallest passing byte
/// and whole SIMD blocks below it are skipped. `top` is reused scratch (capacity k + 1).
template <class Sample, class Passes>
void top_k_row(const Sample* row, cfar::bin_span cols, std::size_t k, std::uint8_t byte_floor,
               Passes&& passes, std::vector<ranked_bin<Sample>>& top) {
  top.clear();
  auto offer = [&](std::size_t j) {
    const Sample v = row[j];
    // Bins arrive in ascending order: a later equal value never displaces an earlier one.
    if (top.size() == k && !(v > top.back().value)) return;
    std::size_t pos = top.size();
    while (pos > 0 && v > top[pos - 1].value) --pos;
    top.insert(top.begin() + static_cast<std::ptrdiff_t>(pos),
               ranked_bin<Sample>{v, static_cast<std::uint32_t>(j)});
    if (top.size() > k) top.pop_back();
  };
  if constexpr (std::is_same_v<Sample, std::uint8_t>) {
    std::size_t j = cols.first;
    std::uint8_t skip_below = byte_floor;
    while (j < cols.last) {
      j += first_at_least(row + j, cols.last - j, skip_below);
      if (j >= cols.last) break;
      offer(j);
      ++j;
      // Once full, only a strictly stronger bin can enter: skip everything else.
      if (top.size() == k) {
        if (top.back().value == 255) break;
        skip_below = std::max(byte_floor, static_cast<std::uint8_t>(top.back().value + 1));
      }
    }
  } else {
    for (std::size_t j = cols.first; j < cols.last; ++j) {
      if (passes(static_cast<double>(row[j]))) offer(j);
    }
  }
}

/// Smallest byte passing `passes`, or nullopt-like 256 when none does.
template <class Passes>
[[nodiscard]] int smallest_passing_byte(Passes&& passes) {
  int b = 0;
  while (b < 256 && !passes(static_cast<double>(b))) ++b;
  return b;
}

}  // namespace radar_extract::extractors::detail
