// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <string>

#include <radar_extract/cfar/detail/scratch.hpp>
#include <radar_extract/cfar/reference_cells.hpp>
#include <radar_extract/cfar/reference_window.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/parameter.hpp>

namespace radar_extract::cfar {

/// @brief OS: Z = the k-th smallest reference cell.
/// as_coded: k is 0-based (k = 50 of 100 is the 51st smallest) and the window has no guard
/// cells (the code ignores the guard parameter). paper: k is 1-based (textbook x_(k)) and
/// the guard cells are used.
struct order_statistic {
  std::size_t k = 50;  ///< the order statistic

  /// Text parameter: `k`.
  [[nodiscard]] static parameter_table<order_statistic> parameters() {
    return {count_parameter<order_statistic>("k", "order statistic (0-based as coded)",
                                             &order_statistic::k)};
  }

  /// As coded, the authors compute OS powers in float through cv::exp and round T*Z to
  /// float: with a scaled threshold on square-law power the detector settles the cells
  /// within detail::authors_tie_band of the threshold (exact ties such as T = 1000, 30 byte
  /// steps) with those numerics (detail/authors_power.hpp); every other cell is unaffected.
  static constexpr bool authors_float_ties = true;

  [[nodiscard]] rank_range ranks(std::size_t /*n*/, fidelity mode) const noexcept {
    const std::size_t r = mode == fidelity::as_coded ? k : k - 1;
    return {r, r + 1};
  }
  [[nodiscard]] std::size_t guard(const reference_window& w, fidelity mode) const noexcept {
    return mode == fidelity::as_coded ? 0 : w.guard;
  }
  void validate(const reference_window& w, fidelity mode) const {
    const std::size_t lo = mode == fidelity::as_coded ? 0 : 1;
    const std::size_t hi = mode == fidelity::as_coded ? w.size() - 1 : w.size();
    if (k < lo || k > hi)
      throw input_error("cfar::order_statistic::k", "k = " + std::to_string(k) + " must lie in [" +
                                                        std::to_string(lo) + ", " +
                                                        std::to_string(hi) + "]");
  }
  [[nodiscard]] double estimate(const reference_cells& c) const {
    auto& v = detail::generic_scratch();
    v.assign(c.lag.begin(), c.lag.end());
    v.insert(v.end(), c.lead.begin(), c.lead.end());
    const auto r = static_cast<std::ptrdiff_t>(ranks(v.size(), c.mode).first);
    std::nth_element(v.begin(), v.begin() + r, v.end());
    return v[static_cast<std::size_t>(r)];
  }
};

}  // namespace radar_extract::cfar
