// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include <radar_extract/cfar/range_gate.hpp>
#include <radar_extract/concepts.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/extractors/detail/cen2019_image.hpp>
#include <radar_extract/extractors/detail/range_parameters.hpp>
#include <radar_extract/extractors/fidelity.hpp>
#include <radar_extract/parameter.hpp>
#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::extractors {

/// @brief Cen 2019 (paper §III-12; vtr3 `Cen2019`): a spatial extractor on the polar image.
/// 1. `s = b/2` (dB); Prewitt gradients (gx across azimuth, gy along range, REFLECT_101 at
///    every image border), `|g|` min-max normalised over the whole image (0 if flat);
/// 2. `s' = s - mean(s)` over the whole image, `H = (1 - |g|) s'`;
/// 3. pixels in descending H (ties: lower linear index first, the documented tie-break); for
///    each unvisited pixel a region `[r_low, r_high]` along its azimuth bounded by the nearest
///    negative s' below (exclusive) and above (inclusive), stored when all its cells are
///    unvisited, `[r_low-1, r_high]` then marked visited; until `l_max` regions or the
///    visited budget `rows*(maxcol-mincol+1)` is spent;
/// 4. a point per region at its argmax H over `[r_low, r_high)`, kept only when azimuth a-1
///    or a+1 (wrapping at 0 / rows-1) has a visited cell in those columns.
/// `as_coded`: columns `[minr/res + w2 + guard + 1, maxr/res - w2 - guard]` (the CFAR window
/// shift the vtr3 code applies) with its double/int boundary arithmetic; `paper`: the bins whose
/// range lies in [min, max]. Every index the authors leave unchecked is guarded (pixel list
/// exhausted, r_low-1 < 0, empty regions, one-row scans) and a constant image gives no points.
/// `intensity` is the sample at the point.
struct cen2019 {
  std::size_t l_max = 300;  ///< regions to grow (Table I: F1 400, F2 300)
  std::size_t width = 101;  ///< as-coded window shift: reference width (w2 = width/2)
  std::size_t guard = 5;    ///< as-coded window shift: guard cells
  double min_range_m = 2.0;
  double max_range_m = 80.0;
  fidelity mode = fidelity::as_coded;

  /// Text parameters: `l_max`, `width`, `guard`, then the range gate and `fidelity`.
  [[nodiscard]] static parameter_table<cen2019> parameters() {
    using X = cen2019;
    parameter_table<X> t{
        count_parameter<X>("l_max", "regions to grow", &X::l_max,
                           {.min = 1, .max = 100000000, .max_reason = "regions grown per scan"}),
        count_parameter<X>("width", "as coded: window width of the column shift", &X::width),
        count_parameter<X>("guard", "as coded: guard cells of the column shift", &X::guard)};
    for (auto& p : detail::range_parameters<X>()) t.push_back(std::move(p));
    return t;
  }

  /// Throws input_error naming the first bad parameter.
  void validate() const {
    if (l_max == 0 || l_max > 100000000) throw input_error("cen2019.l_max", "must be >= 1");
    if (width > 100000) throw input_error("cen2019.width", "must be <= 100000");
    if (guard > 100000) throw input_error("cen2019.guard", "must be <= 100000");
    if (!(min_range_m >= 0.0) || !(max_range_m >= min_range_m) || !(max_range_m < 1e9))
      throw input_error("cen2019.min_range/max_range", "need 0 <= min_range <= max_range");
  }

  /// The double column limits (mincol, maxcol) of the authors' loop for this scan; in paper
  /// mode the first and last in-range bins.
  [[nodiscard]] std::pair<double, double> limits(double resolution, double range_offset,
                                                 std::size_t bins) const noexcept {
    const auto cols = static_cast<double>(bins);
    if (mode == fidelity::paper) {
      const auto s = cfar::range_columns(min_range_m, max_range_m, resolution, range_offset, bins);
      if (s.empty()) return {1.0, 0.0};
      return {static_cast<double>(s.first), static_cast<double>(s.last - 1)};
    }
    const std::size_t w = width % 2 == 0 ? width + 1 : width;
    const auto shift = static_cast<double>(w / 2 + guard);
    double mincol = min_range_m / resolution + shift + 1.0;
    if (mincol > cols || mincol < 0) mincol = 0;
    double maxcol = max_range_m / resolution - shift;
    if (maxcol > cols || maxcol < 0) maxcol = cols;
    return {mincol, maxcol};
  }

  /// Appends the points of `scan` to `out` (sorted by azimuth, then range).
  template <ScanSample Sample>
  void extract(const polar_scan_view<Sample>& scan, point_cloud& out) const;
};

template <ScanSample Sample>
void cen2019::extract(const polar_scan_view<Sample>& scan, point_cloud& out) const {
  validate();
  if (scan.empty()) return;
  const std::size_t rows = scan.azimuth_count;
  const std::size_t cols = scan.bin_count;
  const auto [mincol, maxcol] = limits(scan.range_resolution, scan.range_offset, cols);
  // Candidate columns: integers r with mincol <= r <= maxcol, inside the row.
  const auto c_first = static_cast<std::size_t>(std::max(0.0, std::ceil(mincol)));
  const auto c_last = static_cast<std::size_t>(
      std::clamp(std::floor(maxcol) + 1.0, 0.0, static_cast<double>(cols)));
  if (c_first >= c_last) return;
  // Guard: a constant image has no structure (s' = 0 everywhere); the authors' loop would
  // grow one window-wide region per azimuth and emit a point on each.
  if (std::adjacent_find(scan.samples.begin(), scan.samples.end(), std::not_equal_to<>()) ==
      scan.samples.end())
    return;
  const std::size_t wcols = c_last - c_first;

  detail::cen2019_workspace& w = detail::cen2019_scratch();
  const detail::cen2019_image img(scan, c_first, c_last, w);

  // Order the candidate pixels by descending H with a bucket pass on the float's bit pattern;
  // buckets are sorted only when the region loop reaches them.
  const std::size_t count = rows * wcols;
  std::vector<std::uint32_t>& keys = w.keys;
  keys.resize(count);
  for (std::size_t a = 0; a < rows; ++a)
    for (std::size_t c = 0; c < wcols; ++c)
      keys[a * wcols + c] = detail::descending_key(img.h(a, c));
  constexpr std::size_t bucket_bits = 16;
  constexpr std::size_t nbuckets = std::size_t{1} << bucket_bits;
  std::vector<std::uint32_t>& start = w.start;
  start.assign(nbuckets + 1, 0);
  for (const std::uint32_t k : keys) ++start[(k >> (32 - bucket_bits)) + 1];
  for (std::size_t b = 0; b < nbuckets; ++b) start[b + 1] += start[b];
  std::vector<std::uint32_t>& order = w.order;
  order.resize(count);
  {
    std::vector<std::uint32_t>& fill = w.fill;
    fill.assign(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < count; ++i)
      order[fill[keys[i] >> (32 - bucket_bits)]++] = static_cast<std::uint32_t>(i);
  }

  std::vector<std::uint8_t>& visited = w.visited;
  visited.assign(rows * cols, 0);
  struct region {
    std::size_t a;
    long lo;
    long hi;
  };
  std::vector<region> regions;
  std::size_t l = 0;
  long long visited_count = 0;
  const auto budget = static_cast<long long>(static_cast<double>(rows) * (maxcol - mincol + 1));
  const long mincol_i = static_cast<long>(mincol);       // int(mincol)
  const long maxcol_m1 = static_cast<long>(maxcol - 1);  // int(maxcol - 1)
  bool done = false;
  for (std::size_t b = 0; b < nbuckets && !done; ++b) {
    const std::size_t bucket = nbuckets - 1 - b;  // largest keys first
    auto* lo_it = order.data() + start[bucket];
    auto* hi_it = order.data() + start[bucket + 1];
    if (lo_it == hi_it) continue;
    std::sort(lo_it, hi_it, [&](std::uint32_t x, std::uint32_t y) {
      return keys[x] != keys[y] ? keys[x] > keys[y] : x < y;
    });
    for (auto* it = lo_it; it != hi_it; ++it) {
      if (!(l < l_max && visited_count < budget)) {
        done = true;
        break;
      }
      const std::size_t a = *it / wcols;
      const long r = static_cast<long>(c_first + *it % wcols);
      if (visited[a * cols + static_cast<std::size_t>(r)] != 0) continue;
      long r_low = mincol_i;
      for (long k = r - 1; static_cast<double>(k) >= mincol; --k) {
        if (img.s_prime(a, k) < 0.0F) {
          r_low = k + 1;
          break;
        }
      }
      long r_high = maxcol_m1;
      for (long k = r + 1; static_cast<double>(k) < maxcol; ++k) {
        if (img.s_prime(a, k) < 0.0F) {
          r_high = k;
          break;
        }
      }
      bool all_free = true;
      for (long k = r_low; k <= r_high; ++k) {
        if (k >= 0 && k < static_cast<long>(cols) &&
            visited[a * cols + static_cast<std::size_t>(k)]) {
          all_free = false;
          break;
        }
      }
      if (all_free) {
        regions.push_back({a, r_low, r_high});
        ++l;
      }
      for (long k = r_low - 1; k <= r_high; ++k) {
        if (k >= 0 && k < static_cast<long>(cols))
          visited[a * cols + static_cast<std::size_t>(k)] = 1;
        ++visited_count;
      }
    }
  }

  const std::size_t first_out = out.size();
  for (const region& g : regions) {
    if (g.hi <= g.lo) continue;  // empty: the authors' cv::Range would assert
    const std::size_t am = rows == 1 ? 0 : (g.a == 0 ? rows - 1 : g.a - 1);
    const std::size_t ap = rows == 1 ? 0 : (g.a + 1 == rows ? 0 : g.a + 1);
    bool adjacent = false;
    for (long k = g.lo; k < g.hi && !adjacent; ++k) {
      if (k < 0 || k >= static_cast<long>(cols)) continue;
      const auto kk = static_cast<std::size_t>(k);
      adjacent = visited[am * cols + kk] != 0 || visited[ap * cols + kk] != 0;
    }
    if (!adjacent) continue;
    long best = g.lo;
    float best_h = -std::numeric_limits<float>::infinity();
    for (long k = g.lo; k < g.hi; ++k) {
      const float hv = img.h_any(g.a, k);
      if (hv > best_h) {
        best_h = hv;
        best = k;
      }
    }
    const auto bin = static_cast<std::size_t>(best);
    out.push_back(make_point(scan.range_of_bin(static_cast<double>(bin)), scan.azimuths_rad[g.a],
                             scan.timestamps_us[g.a], static_cast<std::uint32_t>(g.a),
                             static_cast<float>(scan.at(g.a, bin))));
  }
  std::sort(out.points.begin() + static_cast<std::ptrdiff_t>(first_out), out.points.end(),
            [](const radar_point& x, const radar_point& y) {
              return x.azimuth_index != y.azimuth_index ? x.azimuth_index < y.azimuth_index
                                                        : x.range_m < y.range_m;
            });
}

static_assert(Extractor<cen2019, std::uint8_t> && Extractor<cen2019, float>);

}  // namespace radar_extract::extractors
