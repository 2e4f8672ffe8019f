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
  /// Sums of x[i .. i+n-1] for i in [lo, hi-n]; `pre` and `suf` are scratch of x's size.
  block_sums(std::span<const double> x, std::size_t lo, std::size_t hi, std::size_t n,
             std::span<double> pre, std::span<double> suf) noexcept
      : suf_(suf) {
    for (std::size_t b = lo; b < hi; b += n) {
      const std::size_t e = b + n < hi ? b + n : hi;
      double run = 0.0;
      for (std::size_t i = b; i < e; ++i) pre[i] = run += x[i];
      run = 0.0;
      for (std::size_t i = e; i-- > b;) suf[i] = run += x[i];
    }
    // In place: a window not starting a block is its block's suffix plus the next prefix.
    for (std::size_t b = lo; b < hi; b += n) {
      for (std::size_t i = b + 1; i < b + n && i + n <= hi; ++i) suf[i] += pre[i + n - 1];
    }
  }
  /// Sum of x[a .. a+n-1]; lo <= a and a+n <= hi.
  [[nodiscard]] double window(std::size_t a) const noexcept { return suf_[a]; }

 private:
  std::span<double> suf_;
};

/// @brief block_sums of x and of x*x in one set of passes (VI's sums and sums of squares).
class block_sums_and_squares {
 public:
  block_sums_and_squares(std::span<const double> x, std::size_t lo, std::size_t hi, std::size_t n,
                         std::span<double> pre, std::span<double> suf, std::span<double> pre_sq,
                         std::span<double> suf_sq) noexcept
      : suf_(suf), suf_sq_(suf_sq) {
    for (std::size_t b = lo; b < hi; b += n) {
      const std::size_t e = b + n < hi ? b + n : hi;
      double run = 0.0;
      double run_sq = 0.0;
      for (std::size_t i = b; i < e; ++i) {
        pre[i] = run += x[i];
        pre_sq[i] = run_sq += x[i] * x[i];
      }
      run = 0.0;
      run_sq = 0.0;
      for (std::size_t i = e; i-- > b;) {
        suf[i] = run += x[i];
        suf_sq[i] = run_sq += x[i] * x[i];
      }
    }
    for (std::size_t b = lo; b < hi; b += n) {
      for (std::size_t i = b + 1; i < b + n && i + n <= hi; ++i) {
        suf[i] += pre[i + n - 1];
        suf_sq[i] += pre_sq[i + n - 1];
      }
    }
  }
  /// Sum of x[a .. a+n-1].
  [[nodiscard]] double window(std::size_t a) const noexcept { return suf_[a]; }
  /// Sum of x[a .. a+n-1]^2.
  [[nodiscard]] double window_sq(std::size_t a) const noexcept { return suf_sq_[a]; }

 private:
  std::span<double> suf_;
  std::span<double> suf_sq_;
};

}  // namespace radar_extract::cfar::detail
