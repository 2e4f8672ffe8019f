// SPDX-License-Identifier: BSD-3-Clause
// custom_extractor: a user-written extractor plugged into the library's pipeline twice: as a
// compile-time `Extractor` (radar_extract::extract) and by name through a registry next to the
// shipped 13. It checks its own output on a synthetic scan and exits non-zero on failure.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <vector>

#include <fmt/core.h>

#include <radar_extract/concepts.hpp>
#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/parameter.hpp>

namespace rx = radar_extract;
namespace ex = rx::extractors;

/// Local maxima of each azimuth that stand `min_contrast_db` above the row's median-ish
/// floor (the row mean in dB here): a few lines are enough to be a full extractor.
struct local_maxima {
  double min_contrast_db = 20.0;
  double min_range_m = 2.0;

  /// Its text parameters, declared next to its fields: the registry reads them from here.
  [[nodiscard]] static rx::parameter_table<local_maxima> parameters() {
    return {rx::real_parameter<local_maxima>("contrast", "dB above the row mean",
                                             &local_maxima::min_contrast_db),
            rx::real_parameter<local_maxima>("min_range", "closest range tested (m)",
                                             &local_maxima::min_range_m, rx::metres_range)};
  }

  template <rx::ScanSample S>
  void extract(const rx::polar_scan_view<S>& scan, rx::point_cloud& out) const {
    for (std::size_t a = 0; a < scan.azimuth_count; ++a) {
      const auto row = scan.row(a);
      double mean_db = 0.0;
      for (const S v : row) mean_db += static_cast<double>(v) / 2.0;
      mean_db /= static_cast<double>(row.size());
      for (std::size_t j = 1; j + 1 < row.size(); ++j) {
        const double db = static_cast<double>(row[j]) / 2.0;
        if (scan.range_of_bin(static_cast<double>(j)) < min_range_m) continue;
        if (db - mean_db >= min_contrast_db && row[j] > row[j - 1] && row[j] >= row[j + 1])
          out.push_back(rx::make_point(scan.range_of_bin(static_cast<double>(j)),
                                       scan.azimuths_rad[a], scan.timestamps_us[a],
                                       static_cast<std::uint32_t>(a), static_cast<float>(row[j])));
      }
    }
  }
};
static_assert(rx::Extractor<local_maxima, std::uint8_t> && rx::Extractor<local_maxima, float>);

int main(int argc, char** argv) {
  // No options: an argument is a mistake to report (--help included), not one to ignore.
  if (argc > 1) {
    fmt::print(
        stderr,
        "custom_extractor: takes no arguments (got '{}'); it checks itself on a synthetic scan\n",
        argv[1]);
    return 2;
  }
  try {
    // A scan with a target at 30 m on every azimuth over a weak floor.
    rx::polar_scan<std::uint8_t> scan(100, 1000, 0.05);
    for (std::size_t a = 0; a < 100; ++a) {
      scan.timestamps_us()[a] = static_cast<std::int64_t>(a) * 625;
      for (std::size_t j = 0; j < 1000; ++j)
        scan.at(a, j) = static_cast<std::uint8_t>(40 + (j * 13) % 7);
      for (int d = -3; d <= 3; ++d)
        scan.at(a, static_cast<std::size_t>(600 + d)) = static_cast<std::uint8_t>(200 - 10 * d * d);
    }
    // 1. compile-time use.
    const auto direct = rx::extract(local_maxima{}, scan.view());
    // 2. by name, with a parameter, through a registry that also holds the shipped 13.
    ex::registry reg = ex::registry::builtin();
    reg.add<local_maxima>("local_max", "local maxima above the row mean", {}, {});
    const auto by_name = rx::extract(reg.make("local_max", "", {{"contrast", "25"}}), scan.view());
    const auto shipped = rx::extract(reg.make("kstrong", "paper-F2"), scan.view());

    bool ok = direct.size() == 100 && by_name.size() == 100 && shipped.size() > 0;
    for (const auto& p : direct)
      ok = ok && std::abs(p.range_m - 30.0) < 1e-9 && p.timestamp_us == 625 * p.azimuth_index;
    fmt::print("local_maxima: {} points direct, {} by name; kstrong: {} -> {}\n", direct.size(),
               by_name.size(), shipped.size(), ok ? "OK" : "FAILED");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "custom_extractor: {}\n", e.what());
    return 1;
  }
}
