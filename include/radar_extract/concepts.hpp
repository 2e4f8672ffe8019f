// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>

#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract {

/// @brief Roles shared across layers.
///
/// `Extractor<X, Sample>`: anything that turns a polar scan into points by
/// `x.extract(scan, out)`, appending to `out` (it never clears it). Every point carries its
/// azimuth's timestamp and angle. Shipped models: the nine `cfar::` detector aliases,
/// `extractors::k_strongest`, `cen2018`, `cen2019`, `cfear`. Write your own by giving a type
/// that member function (see examples/custom_extractor).
template <class X, class Sample = std::uint8_t>
concept Extractor = ScanSample<Sample> &&
    requires(const X& x, const polar_scan_view<Sample>& scan, point_cloud& out) {
  x.extract(scan, out);
};

/// Runs an extractor into a fresh cloud stamped with the scan's timestamp.
template <class Sample, Extractor<Sample> X>
[[nodiscard]] point_cloud extract(const X& extractor, const polar_scan_view<Sample>& scan) {
  point_cloud out;
  out.scan_timestamp_us = scan.timestamp_us;
  extractor.extract(scan, out);
  return out;
}

}  // namespace radar_extract
