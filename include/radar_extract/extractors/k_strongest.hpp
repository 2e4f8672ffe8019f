// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <radar_extract/concepts.hpp>
#include <radar_extract/detail/simd/prefetch.hpp>
#include <radar_extract/error.hpp>
#include <radar_extract/extractors/detail/byte_top_k.hpp>
#include <radar_extract/extractors/detail/columns.hpp>
#include <radar_extract/extractors/detail/range_parameters.hpp>
#include <radar_extract/extractors/detail/top_k.hpp>
#include <radar_extract/extractors/fidelity.hpp>
#include <radar_extract/parameter.hpp>
#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::extractors {

/// @brief K-strongest (paper §III-10; vtr3 `KStrongest`): per azimuth, the `k` strongest bins
/// whose normalised value `z = b/255` is at least `z_min`, each emitted as its own point at
/// `range = j*res + offset` (no peak grouping).
///
/// Ties at the cut (the k-th and (k+1)-th strongest equal, common with 8-bit data):
/// `as_coded` keeps the bins the authors' code keeps — their unstable `std::sort` (comparator on
/// z only) run on their exact sequence, on the rows where the cut is tied (a fast selection
/// finds those rows; elsewhere the set is determined by the values): libstdc++'s introsort
/// (which they used), replayed by detail::selected_prefix, so also when built with libc++.
/// `paper`: the nearer bin (lower index) wins, deterministic on any standard library.
/// Points come out per azimuth in ascending range. `intensity` is the sample on the byte scale.
///
/// Fidelity: `as_coded` tests bins `[int(minr/res), maxr/res)` ignoring the range offset, as
/// the code does; `paper` tests the bins whose range lies in [min_range_m, max_range_m].
struct k_strongest {
  std::size_t k = 3;          ///< points per azimuth (Table I: F1 5, F2 3)
  double z_min = 0.35;        ///< static floor on z = b/255 (vtr3 config; 0.25 old firmware)
  double min_range_m = 2.0;   ///< closest range tested
  double max_range_m = 80.0;  ///< farthest range tested
  fidelity mode = fidelity::as_coded;  ///< paper or as-coded range gate

  /// Text parameters: `k`, `z_min`, then the range gate and `fidelity`.
  [[nodiscard]] static parameter_table<k_strongest> parameters() {
    using X = k_strongest;
    parameter_table<X> t{count_parameter<X>("k", "points per azimuth", &X::k),
                         real_parameter<X>("z_min", "static floor on z = b/255", &X::z_min)};
    for (auto& p : detail::range_parameters<X>()) t.push_back(std::move(p));
    return t;
  }

  /// Throws input_error naming the first bad parameter.
  void validate() const {
    if (k == 0 || k > 100000) throw input_error("kstrong.k", "must be in 1..100000");
    if (!(z_min >= 0.0 && z_min <= 1.0))
      throw input_error("kstrong.z_min", "must be a normalised value in [0, 1]");
    detail::check_range_limits("kstrong", min_range_m, max_range_m);
  }

  /// Whether a sample on the byte scale passes the floor, with the authors' float arithmetic.
  [[nodiscard]] bool passes(double sample) const noexcept {
    return static_cast<float>(sample / 255.0) >= static_cast<float>(z_min);
  }

  /// Appends the points of `scan` to `out`.
  template <ScanSample Sample>
  void extract(const polar_scan_view<Sample>& scan, point_cloud& out) const {
    validate();
    if (scan.empty()) return;
    const auto cols = detail::plain_columns(mode, min_range_m, max_range_m, scan.range_resolution,
                                            scan.range_offset, scan.bin_count);
    if (cols.empty()) return;
    const int floor_byte = detail::smallest_passing_byte([this](double v) { return passes(v); });
    if (std::is_same_v<Sample, std::uint8_t> && floor_byte > 255) return;
    const auto byte_floor = static_cast<std::uint8_t>(floor_byte > 255 ? 255 : floor_byte);
    using entry = detail::ranked_bin<Sample>;
    std::vector<entry> top;
    std::vector<entry> all;
    top.reserve(k + 1);
    // at most k points per azimuth: one allocation instead of the cloud's doublings (capped,
    // so that a large k with a high floor does not reserve what it never fills)
    out.reserve(out.size() +
                std::min(std::min(k, cols.size()) * scan.azimuth_count, std::size_t{1} << 16));
    const auto key = [](Sample v) { return static_cast<float>(static_cast<double>(v) / 255.0); };
    detail::byte_top_k_scratch scratch;
    for (std::size_t a = 0; a < scan.azimuth_count; ++a) {
      const Sample* row = scan.row(a).data();
      const Sample* next = a + 1 < scan.azimuth_count ? scan.row(a + 1).data() : nullptr;
      std::size_t kept = 0;
      if constexpr (std::is_same_v<Sample, std::uint8_t>) {
        top.resize(k + 1);  // byte_top_k_row's places (no-op after the first row)
        // the next row's gated bytes are asked for while this one is read
        const detail::byte_cut cut = detail::byte_top_k_row(row, cols, k, byte_floor, scratch, top,
                                                            detail::simd::path::best, next);
        kept = cut.kept;
        // As coded the authors' sort decides a tied cut (a tied row with at most 16 passing
        // bins keeps byte_top_k_row's bins: libstdc++ sorts so few by its stable insertion
        // sort alone, and authors_byte_top_k_row returns once it has counted them).
        if (mode == fidelity::as_coded && cut.tied)
          detail::authors_byte_top_k_row(row, cols, k, byte_floor, cut, scratch, all, top);
      } else {
        // Float rows: distinct samples may share the authors' z, so as coded they always take
        // the authors' sort. The next row's gated samples are fetched while this one is read.
        if (next != nullptr)
          radar_extract::detail::simd::prefetch(next + cols.first, cols.size() * sizeof(Sample));
        (void)detail::top_k_row(
            row, cols, k, byte_floor, [this](double v) { return passes(v); }, top);
        if (mode == fidelity::as_coded)
          detail::authors_top_k_row(row, cols, k, byte_floor, key, static_cast<float>(z_min), all,
                                    top, detail::kept_order::any);
        std::sort(top.begin(), top.end(),
                  [](const entry& x, const entry& y) { return x.bin < y.bin; });
        kept = top.size();
      }
      const azimuth_points at_azimuth(scan.azimuths_rad[a], scan.timestamps_us[a],
                                      static_cast<std::uint32_t>(a));
      // one resize a row, then plain writes (push_back's capacity check a point cost more)
      const std::size_t first_point = out.size();
      out.points.resize(first_point + kept);
      radar_point* written = out.points.data() + first_point;
      for (std::size_t i = 0; i < kept; ++i)
        written[i] = at_azimuth.at(scan.range_of_bin(static_cast<double>(top[i].bin)),
                                   static_cast<float>(top[i].value));
    }
  }
};

static_assert(Extractor<k_strongest, std::uint8_t> && Extractor<k_strongest, float>);

}  // namespace radar_extract::extractors
