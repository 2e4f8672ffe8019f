// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include <radar_extract/detail/simd/batch.hpp>
#include <radar_extract/extractors/detail/gaussian_kernel.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::extractors::detail {

/// Prewitt magnitude^2 of the dB image at (up, mid, down rows; columns jm, j, jp), in the one
/// evaluation order the reference implementation uses too (exact for 8-bit input anyway).
[[nodiscard]] inline float prewitt_mag2(const float* u, const float* m, const float* d,
                                        std::size_t jm, std::size_t j, std::size_t jp) noexcept {
  const float gx = ((u[jm] + u[j]) + u[jp]) - ((d[jm] + d[j]) + d[jp]);
  const float gy = ((u[jm] + m[jm]) + d[jm]) - ((u[jp] + m[jp]) + d[jp]);
  return gx * gx + gy * gy;
}

/// Prewitt magnitude^2 of the interior columns j in [1, n - 1) of one row into out[j], with
/// their smallest and largest folded into `lo` and `hi` as `v < lo ? v : lo` (and `v > hi`)
/// does. Over the toolkit's float batches (detail/simd/): each lane takes the scalar
/// operations in the same order (exact), and the fold, a per-lane select, gives the scalar
/// fold's result in any order (a NaN v is skipped, a NaN start is kept, as in the scalar
/// loop). `path::scalar` runs the scalar loop alone (the tests compare the two).
inline void prewitt_row(
    const float* u, const float* m, const float* d, std::size_t n, float* out, float& lo, float& hi,
    radar_extract::detail::simd::path path = radar_extract::detail::simd::path::best) noexcept {
  namespace simd = radar_extract::detail::simd;
  using batch = simd::batch<float>;
  constexpr std::size_t bw = batch::size;
  std::size_t j = 1;
  if (path != simd::path::scalar && n >= bw + 2) {
    batch vlo(lo);
    batch vhi(hi);
    for (; j + bw < n; j += bw) {
      const auto at = [&](const float* r, std::size_t k) { return batch::load_unaligned(r + k); };
      const batch gx =
          ((at(u, j - 1) + at(u, j)) + at(u, j + 1)) - ((at(d, j - 1) + at(d, j)) + at(d, j + 1));
      const batch gy = ((at(u, j - 1) + at(m, j - 1)) + at(d, j - 1)) -
                       ((at(u, j + 1) + at(m, j + 1)) + at(d, j + 1));
      const batch v = gx * gx + gy * gy;
      v.store_unaligned(out + j);
      vlo = xsimd::select(v < vlo, v, vlo);
      vhi = xsimd::select(v > vhi, v, vhi);
    }
    alignas(64) float l[bw];  // (64: an AVX build's batch is 32 bytes)
    alignas(64) float h[bw];
    vlo.store_aligned(l);
    vhi.store_aligned(h);
    for (std::size_t t = 0; t < bw; ++t) {
      lo = l[t] < lo ? l[t] : lo;
      hi = h[t] > hi ? h[t] : hi;
    }
  }
  for (; j + 1 < n; ++j) {
    const float v = prewitt_mag2(u, m, d, j - 1, j, j + 1);
    out[j] = v;
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
  }
}

/// Sort key whose unsigned order is the float order (and -0 == +0).
[[nodiscard]] inline std::uint32_t descending_key(float h) noexcept {
  if (h == 0.0F) h = 0.0F;
  const auto bits = std::bit_cast<std::uint32_t>(h);
  return (bits & 0x80000000U) != 0 ? ~bits : bits | 0x80000000U;
}

/// Per-thread scratch buffers of Cen 2019, reused from scan to scan: the images are a few MB,
/// and allocating them per call cost more (page faults, zeroing) than computing them.
struct cen2019_workspace {
  std::vector<float> sp;              ///< s' over the extended window
  std::vector<float> h;               ///< H over the extended window (|g|^2 first)
  std::vector<float> rows3;           ///< three dB rows for the Prewitt pass
  std::vector<float> mag_row;         ///< |g|^2 of one whole row
  std::vector<std::uint32_t> keys;    ///< descending keys of the candidates
  std::vector<std::uint32_t> order;   ///< candidates bucketed by key
  std::vector<std::uint32_t> start;   ///< bucket starts
  std::vector<std::uint32_t> fill;    ///< bucket fill cursors
  std::vector<std::uint8_t> visited;  ///< the authors' R (inverted: 1 = visited)
};

/// This thread's Cen 2019 workspace.
[[nodiscard]] inline cen2019_workspace& cen2019_scratch() {
  thread_local cen2019_workspace w;
  return w;
}

/// @brief Cen 2019's per-pixel images: s' and H over columns [c_first-1, c_last+1) (clamped),
/// with the min/max gradient normalisation and the mean taken over the whole image.
/// The dB image is never materialised: three dB rows at a time feed the Prewitt pass.
class cen2019_image {
 public:
  template <ScanSample Sample>
  cen2019_image(const polar_scan_view<Sample>& scan, std::size_t c_first, std::size_t c_last,
                cen2019_workspace& w)
      : rows_(scan.azimuth_count), cols_(scan.bin_count), sp_(w.sp), h_(w.h) {
    e_first_ = c_first > 0 ? c_first - 1 : 0;
    e_last_ = std::min(cols_, c_last + 1);
    ew_ = e_last_ - e_first_;
    c_first_off_ = c_first - e_first_;
    // Mean of s = b/2 over the whole image.
    double sum = 0.0;
    if constexpr (std::is_same_v<Sample, std::uint8_t>) {
      std::uint64_t isum = 0;
      for (const std::uint8_t b : scan.samples) isum += b;
      sum = static_cast<double>(isum) / 2.0;
    } else {
      for (const float b : scan.samples) sum += static_cast<double>(b * 0.5F);
    }
    const double mean = sum / static_cast<double>(scan.samples.size());
    // dB rows in a three-slot ring (slot = row % 3), converted once each.
    w.rows3.resize(3 * cols_);
    std::size_t held[3] = {rows_, rows_, rows_};  // rows_ = none
    auto db_row = [&](std::size_t r) -> const float* {
      float* dst = w.rows3.data() + (r % 3) * cols_;
      if (held[r % 3] != r) {
        const Sample* src = scan.samples.data() + r * cols_;
        for (std::size_t j = 0; j < cols_; ++j) dst[j] = static_cast<float>(src[j]) * 0.5F;
        held[r % 3] = r;
      }
      return dst;
    };
    // |g|^2 over the extended window goes into h_ first; H overwrites it below.
    h_.resize(rows_ * ew_);
    sp_.resize(rows_ * ew_);
    w.mag_row.resize(cols_);
    float lo = std::numeric_limits<float>::infinity();
    float hi = -std::numeric_limits<float>::infinity();
    for (std::size_t a = 0; a < rows_; ++a) {
      const std::size_t ru = reflect_101(static_cast<std::ptrdiff_t>(a) - 1, rows_);
      const std::size_t rd = reflect_101(static_cast<std::ptrdiff_t>(a) + 1, rows_);
      const float* u = db_row(ru);
      const float* m = db_row(a);
      const float* d = db_row(rd);
      float* mag = h_.data() + a * ew_;
      if (cols_ == 1) {
        const float v = prewitt_mag2(u, m, d, 0, 0, 0);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        mag[0] = v;
        continue;
      }
      // the whole row's |g|^2 (reflect-101 at both ends), of which the window is kept
      const float e0 = prewitt_mag2(u, m, d, 1, 0, 1);
      const float e1 = prewitt_mag2(u, m, d, cols_ - 2, cols_ - 1, cols_ - 2);
      float* row = w.mag_row.data();
      row[0] = e0;
      row[cols_ - 1] = e1;
      float rlo = std::min(e0, e1);
      float rhi = std::max(e0, e1);
      prewitt_row(u, m, d, cols_, row, rlo, rhi);
      lo = std::min(lo, rlo);
      hi = std::max(hi, rhi);
      std::memcpy(mag, row + e_first_, ew_ * sizeof(float));
    }
    const double gmin = static_cast<double>(std::sqrt(lo));
    const double gmax = static_cast<double>(std::sqrt(hi));
    const double scale =
        gmax - gmin > std::numeric_limits<double>::epsilon() ? 1.0 / (gmax - gmin) : 0.0;
    const double shift = -gmin * scale;
    for (std::size_t a = 0; a < rows_; ++a) {
      const Sample* src = scan.samples.data() + a * cols_ + e_first_;
      float* hr = h_.data() + a * ew_;
      float* sr = sp_.data() + a * ew_;
      for (std::size_t c = 0; c < ew_; ++c) {
        const float g = static_cast<float>(static_cast<double>(std::sqrt(hr[c])) * scale + shift);
        const float s =
            static_cast<float>(static_cast<double>(static_cast<float>(src[c]) * 0.5F) - mean);
        sr[c] = s;
        hr[c] = (1.0F - g) * s;
      }
    }
  }

  /// H at candidate column index c (0 = c_first).
  [[nodiscard]] float h(std::size_t a, std::size_t c) const noexcept {
    return h_[a * ew_ + c + c_first_off_];
  }
  /// H at absolute column k (inside [c_first-1, c_last+1)).
  [[nodiscard]] float h_any(std::size_t a, long k) const noexcept {
    return h_[a * ew_ + static_cast<std::size_t>(k) - e_first_];
  }
  /// s' at absolute column k (inside [c_first-1, c_last+1)).
  [[nodiscard]] float s_prime(std::size_t a, long k) const noexcept {
    return sp_[a * ew_ + static_cast<std::size_t>(k) - e_first_];
  }

 private:
  std::size_t rows_;
  std::size_t cols_;
  std::size_t e_first_ = 0;
  std::size_t e_last_ = 0;
  std::size_t ew_ = 0;
  std::size_t c_first_off_ = 0;
  std::vector<float>& sp_;
  std::vector<float>& h_;
};

}  // namespace radar_extract::extractors::detail
