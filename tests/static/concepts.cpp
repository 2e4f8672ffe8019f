// SPDX-License-Identifier: BSD-3-Clause
// Compiling this file is the test: every role concept accepts its models and rejects others.
#include <radar_extract/concepts.hpp>

namespace {
struct toy_extractor {
  void extract(const radar_extract::polar_scan_view<std::uint8_t>&,
               radar_extract::point_cloud&) const {}
};
struct not_an_extractor {
  void run() const {}
};
}  // namespace

static_assert(radar_extract::Extractor<toy_extractor>);
static_assert(!radar_extract::Extractor<not_an_extractor>);
static_assert(!radar_extract::Extractor<toy_extractor, float>);
static_assert(radar_extract::ScanSample<float> && !radar_extract::ScanSample<double>);
