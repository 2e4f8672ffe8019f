// SPDX-License-Identifier: BSD-3-Clause
// Uses the io target (libpng): writes a Navtech polar PNG and reads it back.
#include <cstdio>

#include <radar_extract/io/navtech_png.hpp>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  radar_extract::polar_scan<std::uint8_t> scan(16, 64, 0.0432);
  for (std::size_t a = 0; a < scan.azimuth_count(); ++a) {
    scan.timestamps_us()[a] = 1000 + static_cast<std::int64_t>(a) * 625;
    scan.at(a, a * 3) = 250;
  }
  scan.set_timestamp_us(1000);
  radar_extract::io::navtech_png_options options;
  options.range_resolution = 0.0432;
  options.range_offset = 0.0;
  radar_extract::io::write_navtech_png(argv[1], scan.view());
  const auto back = radar_extract::io::read_navtech_png(argv[1], options);
  const bool ok = back.azimuth_count() == 16 && back.bin_count() == 64 && back.at(5, 15) == 250 &&
                  back.timestamps_us()[15] == scan.timestamps_us()[15];
  std::printf("io round trip: %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
