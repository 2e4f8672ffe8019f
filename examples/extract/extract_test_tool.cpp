// SPDX-License-Identifier: BSD-3-Clause
// extract_test_tool: writes a synthetic Oxford-layout scan with known targets (`make OUT.png
// [START_US [ROW ROW_TIME_US]]`: azimuth times from START_US, optionally one row's time replaced,
// e.g. by INT64_MAX for the reliability suite)
// and checks an extract CSV (`check CSV RANGE_M MIN_POINTS`): exact header, finite values, rows
// sorted by azimuth then range, and at least MIN_POINTS points within 1 m of RANGE_M.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include <radar_extract/io/navtech_png.hpp>

namespace rx = radar_extract;

namespace {

int make(const std::string& out, std::int64_t start_us = 1547131046353776,
         std::optional<std::pair<std::size_t, std::int64_t>> row_time = std::nullopt) {
  rx::polar_scan<std::uint8_t> scan(400, rx::io::oxford_bin_count, rx::io::oxford_range_resolution);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(50.0, 6.0);
  for (std::size_t a = 0; a < 400; ++a) {
    scan.timestamps_us()[a] = start_us + static_cast<std::int64_t>(a) * 625;
    for (std::size_t j = 0; j < scan.bin_count(); ++j)
      scan.at(a, j) = static_cast<std::uint8_t>(std::clamp(std::lround(noise(rng)), 0L, 255L));
    // A ring at 20 m on every azimuth (a wall all around).
    const double centre = 20.0 / rx::io::oxford_range_resolution;
    for (int d = -6; d <= 6; ++d) {
      const auto j = static_cast<std::size_t>(std::lround(centre) + d);
      scan.at(a, j) =
          static_cast<std::uint8_t>(std::max<double>(scan.at(a, j), 210.0 - 2.0 * d * d));
    }
  }
  scan.set_timestamp_us(scan.timestamps_us()[0]);
  if (row_time) scan.timestamps_us()[row_time->first % 400] = row_time->second;
  rx::io::write_navtech_png(out, scan.view());
  return 0;
}

int check(const std::string& csv, double range, std::size_t min_points) {
  std::ifstream in(csv);
  std::string line;
  if (!std::getline(in, line) ||
      line != "azimuth_index,timestamp_us,range_m,azimuth_rad,x_m,y_m,intensity") {
    fmt::print(stderr, "{}: bad header '{}'\n", csv, line);
    return 1;
  }
  std::size_t near = 0;
  std::size_t rows = 0;
  long prev_az = -1;
  double prev_r = -1e300;
  long long prev_t = -1;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(s, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    if (v.size() != 7 ||
        !std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); })) {
      fmt::print(stderr, "{}: bad row '{}'\n", csv, line);
      return 1;
    }
    const auto az = static_cast<long>(v[0]);
    const auto t = static_cast<long long>(v[1]);
    if (t == prev_t || az != prev_az) prev_r = (az != prev_az || t != prev_t) ? -1e300 : prev_r;
    if ((t == prev_t && az < prev_az) || (az == prev_az && t == prev_t && v[2] < prev_r)) {
      fmt::print(stderr, "{}: rows not sorted at '{}'\n", csv, line);
      return 1;
    }
    if (std::abs(std::hypot(v[4], v[5]) - v[2]) > 1e-3) {
      fmt::print(stderr, "{}: x, y do not match the range at '{}'\n", csv, line);
      return 1;
    }
    prev_az = az;
    prev_r = v[2];
    prev_t = t;
    ++rows;
    if (std::abs(v[2] - range) < 1.0) ++near;
  }
  fmt::print("{}: {} rows, {} within 1 m of {} m\n", csv, rows, near, range);
  return near >= min_points ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.size() == 2 && args[0] == "make") return make(args[1]);
    if (args.size() == 3 && args[0] == "make") return make(args[1], std::stoll(args[2]));
    if (args.size() == 5 && args[0] == "make")
      return make(args[1], std::stoll(args[2]),
                  std::pair{static_cast<std::size_t>(std::stoul(args[3])), std::stoll(args[4])});
    if (args.size() == 4 && args[0] == "check")
      return check(args[1], std::strtod(args[2].c_str(), nullptr),
                   static_cast<std::size_t>(std::strtoul(args[3].c_str(), nullptr, 10)));
  } catch (const std::exception& e) {
    fmt::print(stderr, "extract_test_tool: {}\n", e.what());
    return 1;
  }
  fmt::print(stderr,
             "usage: extract_test_tool make OUT.png [START_US [ROW ROW_TIME_US]] | check CSV "
             "RANGE_M MIN_POINTS\n");
  return 2;
}
