// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Shared by the IS / VI / MSCA row tests: one row through an estimator's fast path and
// through its per-cell estimate(), and the sweep over the real Oxford scans.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <radar_extract/cfar/detector_law.hpp>
#include <radar_extract/cfar/presets.hpp>
#include <radar_extract/concepts.hpp>
#include <radar_extract/io/navtech_png.hpp>

#include "cfar/reference/as_coded.hpp"
#include "cfar/reference/compare.hpp"
#include "cfar/reference/scans.hpp"
#include "support/data.hpp"

namespace radar_extract::test::switching {

namespace cfar = radar_extract::cfar;

/// Largest relative difference between estimate_row and per-cell estimate() over every
/// CUT of every row of `scan` (8-bit, square law, window {guard, cells}).
template <class E>
double worst_row_error(const E& e, const polar_scan<std::uint8_t>& scan, cfar::fidelity mode,
                       cfar::reference_window w = {5, 50}) {
  const auto& table = cfar::square_law::table();
  const std::size_t bins = scan.bin_count();
  const cfar::bin_span cuts{w.reach() + 1, bins - w.reach()};
  std::vector<double> power(bins);
  std::vector<double> z(cuts.size());
  double worst = 0.0;
  for (std::size_t a = 0; a < scan.azimuth_count(); ++a) {
    const auto row = scan.view().row(a);
    for (std::size_t j = 0; j < bins; ++j) power[j] = table[row[j]];
    const cfar::row_context ctx{power, row, &table, cuts, w, mode};
    e.estimate_row(ctx, z);
    for (std::size_t j = cuts.first; j < cuts.last; ++j) {
      const std::span<const double> p(power);
      const cfar::reference_cells c{p.subspan(j - w.guard - w.cells, w.cells),
                                    p.subspan(j + w.guard + 1, w.cells), p[j], mode};
      const double expect = e.estimate(c);
      const double err = std::abs(z[j - cuts.first] - expect) / std::abs(expect);
      worst = std::max(worst, err);
    }
  }
  return worst;
}

/// An estimator seen only through its generic per-cell `estimate()` (no fast path): the
/// detector then computes Z cell by cell.
template <class E>
struct per_cell {
  E inner{};
  void validate(const cfar::reference_window& w, cfar::fidelity mode) const {
    inner.validate(w, mode);
  }
  [[nodiscard]] double estimate(const cfar::reference_cells& c) const { return inner.estimate(c); }
};

/// The detector with estimator `e` gives the same points through the fast path as through
/// per-cell estimates, over small windows and short rows (edge layouts of the block sums,
/// combs and batches), 8-bit and float samples, both fidelities.
template <class E>
void check_small_windows(const E& e, std::size_t min_cells) {
  const auto scan = radar_like_scan(3, 137, 0.0438, 0.0, 61U);
  const auto fscan = to_float(scan);
  for (std::size_t guard = 0; guard <= 2; ++guard) {
    for (std::size_t cells = min_cells; cells <= 13; cells += 3) {
      for (const auto mode : {cfar::fidelity::as_coded, cfar::fidelity::paper}) {
        const cfar::reference_window w{guard, cells};
        const cfar::range_gate gate{0.0, 100.0};
        const cfar::detector<E> fast{
            .estimator = e, .threshold = {3.0}, .window = w, .gate = gate, .mode = mode};
        const cfar::detector<per_cell<E>> slow{
            .estimator = {e}, .threshold = {3.0}, .window = w, .gate = gate, .mode = mode};
        INFO("guard " << guard << " cells " << cells);
        const point_cloud a = radar_extract::extract(fast, scan.view());
        CHECK(a.size() > 0);
        CHECK(cloud_mismatches(a, radar_extract::extract(slow, scan.view())) == 0);
        CHECK(cloud_mismatches(radar_extract::extract(fast, fscan.view()),
                               radar_extract::extract(slow, fscan.view())) == 0);
      }
    }
  }
}

/// The real Oxford scans (all of them in Release, the first 40 azimuths of one otherwise),
/// decoded once per test binary.
inline const std::vector<polar_scan<std::uint8_t>>& oxford_scans() {
  static const std::vector<polar_scan<std::uint8_t>> scans = [] {
    std::vector<polar_scan<std::uint8_t>> out;
    const auto files = radar_extract::test::oxford_scan_files();
#ifdef NDEBUG
    for (const auto& f : files) out.push_back(radar_extract::io::read_navtech_png(f));
#else
    if (!files.empty())
      out.push_back(
          radar_extract::test::first_rows(radar_extract::io::read_navtech_png(files[0]), 40));
#endif
    return out;
  }();
  return scans;
}

/// The detector equals the plain port of the authors' code on `scan`.
template <class Detector>
void check_against_reference(const Detector& d, as_coded::kind k, const as_coded::params& p,
                             const polar_scan<std::uint8_t>& scan, const std::string& what) {
  const point_cloud fast = radar_extract::extract(d, scan.view());
  const point_cloud plain = as_coded::run(k, p, scan.view());
  INFO(what << ": fast " << fast.size() << " points, reference " << plain.size());
  CHECK(plain.size() > 0);
  CHECK(cloud_mismatches(fast, plain) == 0);
}

}  // namespace radar_extract::test::switching
