// SPDX-License-Identifier: BSD-3-Clause
// The README's quick start: read a Navtech polar PNG (or simulate a scan when none is given),
// run the paper's tuned CA-CFAR and an OS-CFAR composed by hand, and print the point counts.
// A bad scan (missing, truncated, of another layout) is reported naming the file, exit 1.
#include <cstdio>
#include <exception>

#include <radar_extract/cfar/presets.hpp>
#include <radar_extract/concepts.hpp>
#include <radar_extract/io/navtech_png.hpp>

namespace rx = radar_extract;

int main(int argc, char** argv) try {
  if (argc > 2) {
    std::fprintf(stderr,
                 "quickstart: takes one scan (a Navtech polar PNG) or none; got %d arguments\n",
                 argc - 1);
    return 1;
  }
  rx::polar_scan<std::uint8_t> scan(400, 3360, 0.04381, -0.31);
  if (argc > 1) {
    scan = rx::io::read_navtech_png(argv[1]);  // Oxford, Boreas or Boreas-RT layout
  } else {
    for (std::size_t a = 0; a < scan.azimuth_count(); ++a) {  // a ring of targets at 30 m
      for (std::size_t b = 0; b < scan.bin_count(); ++b)
        scan.at(a, b) = static_cast<std::uint8_t>(40 + (a * 7 + b * 13) % 11);
      scan.at(a, 692) = 140;
    }
  }

  // A preset from Table I (F2), and a detector composed from policies.
  const auto ca = rx::cfar::presets::ca(rx::cfar::dataset::f2);
  const rx::cfar::os_cfar os{.estimator = {.k = 48},
                             .threshold = {.scale = 30.0},
                             .window = {.guard = 4, .cells = 32},
                             .gate = {.min_range_m = 2.0, .max_range_m = 80.0}};
  const rx::point_cloud ca_points = rx::extract(ca, scan.view());
  const rx::point_cloud os_points = rx::extract(os, scan.view());
  std::printf("CA-CFAR (paper F2): %zu points, OS-CFAR (custom): %zu points\n", ca_points.size(),
              os_points.size());
  if (!ca_points.empty()) {
    const auto& p = ca_points[0];
    std::printf("first point: azimuth %u, %.2f m, (%.2f, %.2f) m, t = %lld us\n", p.azimuth_index,
                p.range_m, p.x_m, p.y_m, static_cast<long long>(p.timestamp_us));
  }
  if (ca_points.empty()) {
    std::fprintf(stderr, "quickstart: CA-CFAR found no point in %s\n",
                 argc > 1 ? argv[1] : "the synthetic scan");
    return 1;
  }
  return 0;
} catch (const std::exception& e) {
  // The readers' errors name the file and the reason (rx::input_error).
  std::fprintf(stderr, "quickstart: %s\n", e.what());
  return 1;
}
