// SPDX-License-Identifier: BSD-3-Clause
// What the authors' code keeps of one 8-bit row: libstdc++'s std::sort of the passing bins in
// bin order by value descending (their comparator), its first k, then in bin order.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <radar_extract/cfar/range_gate.hpp>
#include <radar_extract/extractors/detail/top_k.hpp>

namespace radar_extract::test {

inline std::vector<extractors::detail::ranked_bin<std::uint8_t>> authors_kept(
    const std::uint8_t* row, cfar::bin_span cols, std::size_t k, std::uint8_t floor) {
  using bin = extractors::detail::ranked_bin<std::uint8_t>;
  std::vector<bin> kept;
  for (std::size_t i = cols.first; i < cols.last; ++i)
    if (row[i] >= floor) kept.push_back({row[i], static_cast<std::uint32_t>(i)});
  std::sort(kept.begin(), kept.end(), [](const bin& a, const bin& b) { return a.value > b.value; });
  kept.resize(std::min(k, kept.size()));
  std::sort(kept.begin(), kept.end(), [](const bin& a, const bin& b) { return a.bin < b.bin; });
  return kept;
}

}  // namespace radar_extract::test
