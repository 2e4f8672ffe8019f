// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <chrono>
#include <cstdint>
#include <utility>
#include <vector>

#include <radar_extract/concepts.hpp>
#include <radar_extract/odometry/ct_icp.hpp>
#include <radar_extract/odometry/scan_result.hpp>
#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::odometry {

/// @brief Radar odometry: any `Extractor` turns each polar scan into points, `ct_icp`
/// registers them. The pose of each result is at the scan's own timestamp as its reader set
/// it (Oxford: first azimuth, the file name; Boreas: mid-scan, the file name), in the first
/// scan's sensor frame.
template <class X, class Sample = std::uint8_t>
  requires Extractor<X, Sample>
class pipeline {
 public:
  /// @param extractor the front end (copied)
  /// @param settings  the ICP back end's settings; throws input_error when invalid
  explicit pipeline(X extractor, const ct_icp::settings& settings = {})
      : extractor_(std::move(extractor)), icp_(settings) {}

  /// Extracts and registers one scan; scans must come in time order.
  scan_result process(const polar_scan_view<Sample>& scan) {
    const auto start = std::chrono::steady_clock::now();
    cloud_.clear();
    cloud_.scan_timestamp_us = scan.timestamp_us;
    extractor_.extract(scan, cloud_);
    const double extract_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    scan_result r = icp_.register_cloud(cloud_);
    r.times.extract_ms = extract_ms;
    r.times.total_ms += extract_ms;
    results_.push_back(r);
    return r;
  }

  /// Every result so far, in order.
  [[nodiscard]] const std::vector<scan_result>& results() const noexcept { return results_; }
  /// The points of the last scan (sensor frame), e.g. for plots.
  [[nodiscard]] const point_cloud& last_cloud() const noexcept { return cloud_; }
  /// The back end.
  [[nodiscard]] const ct_icp& back_end() const noexcept { return icp_; }
  /// The front end.
  [[nodiscard]] const X& extractor() const noexcept { return extractor_; }

 private:
  X extractor_;
  ct_icp icp_;
  point_cloud cloud_;
  std::vector<scan_result> results_;
};

}  // namespace radar_extract::odometry
