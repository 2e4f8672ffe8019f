// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <span>

namespace radar_extract::cfar::detail {

/// @brief O(1) sums of every window of n consecutive values without a running sum's
/// cancellation residue: the row [lo, hi) is cut into blocks of n; a window is the suffix
/// of one block plus the prefix of the next, so it only ever adds values inside itself
/// (as accurate as a direct sum, unlike `s += in - out` after a strong return left).
class block_sums {
 public:
  block_sums(std::span<const double> x, std::size_t lo, std::size_t hi, std::size_t n,
             std::span<double> pre, std::span<double> suf) noexcept
      : lo_(lo), n_(n), pre_(pre), suf_(suf) {
    for (std::size_t b = lo; b < hi; b += n) {
      const std::size_t e = b + n < hi ? b + n : hi;
      double run = 0.0;
      for (std::size_t i = b; i < e; ++i) pre[i] = run += x[i];
      run = 0.0;
      for (std::size_t i = e; i-- > b;) suf[i] = run += x[i];
    }
  }
  /// Sum of x[a .. a+n-1]; a >= lo and a+n <= hi.
  [[nodiscard]] double window(std::size_t a) const noexcept {
    return (a - lo_) % n_ == 0 ? suf_[a] : suf_[a] + pre_[a + n_ - 1];
  }

 private:
  std::size_t lo_;
  std::size_t n_;
  std::span<double> pre_;
  std::span<double> suf_;
};

}  // namespace radar_extract::cfar::detail
