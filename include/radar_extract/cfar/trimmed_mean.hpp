// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>

#include <radar_extract/cfar/detail/scratch.hpp>
#include <radar_extract/cfar/reference_cells.hpp>
#include <radar_extract/cfar/reference_window.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/parameter.hpp>

namespace radar_extract::cfar {

/// @brief TM: Z = mean of the sorted reference cells after trimming the n1 smallest and the
/// n2 largest (the whole window is sorted, not each half). as_coded: the code trims n1 from
/// *both* ends (n2 is ignored) and uses no guard cells; paper: n1 low, n2 high, with guard.
struct trimmed_mean {
  std::size_t n1 = 30;  ///< cells trimmed from the bottom (and, as coded, from the top)
  std::size_t n2 = 30;  ///< cells trimmed from the top (paper fidelity only)

  /// Text parameters: `n1`, `n2`.
  [[nodiscard]] static parameter_table<trimmed_mean> parameters() {
    return {count_parameter<trimmed_mean>(
                "n1", "cells trimmed from the bottom (as coded also the top)", &trimmed_mean::n1),
            count_parameter<trimmed_mean>("n2", "cells trimmed from the top (paper only)",
                                          &trimmed_mean::n2)};
  }

  [[nodiscard]] rank_range ranks(std::size_t n, fidelity mode) const noexcept {
    const std::size_t top = mode == fidelity::as_coded ? n1 : n2;
    return {n1, n - top};
  }
  [[nodiscard]] std::size_t guard(const reference_window& w, fidelity mode) const noexcept {
    return mode == fidelity::as_coded ? 0 : w.guard;
  }
  void validate(const reference_window& w, fidelity mode) const {
    const std::size_t top = mode == fidelity::as_coded ? n1 : n2;
    if (n1 + top >= w.size())
      throw input_error("cfar::trimmed_mean::n1/n2",
                        "trimming " + std::to_string(n1) + " + " + std::to_string(top) +
                            " cells leaves none of " + std::to_string(w.size()));
  }
  [[nodiscard]] double estimate(const reference_cells& c) const {
    auto& v = detail::generic_scratch();
    v.assign(c.lag.begin(), c.lag.end());
    v.insert(v.end(), c.lead.begin(), c.lead.end());
    std::sort(v.begin(), v.end());
    const rank_range r = ranks(v.size(), c.mode);
    double s = 0.0;
    for (std::size_t i = r.first; i < r.last; ++i) s += v[i];
    return s / static_cast<double>(r.last - r.first);
  }
};

}  // namespace radar_extract::cfar
