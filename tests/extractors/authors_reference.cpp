// SPDX-License-Identifier: BSD-3-Clause
// Every extractor's as-coded output against the authors' own code (utiasASRL/vtr3 @ffae4e7a,
// g++ 12, OpenCV 4.6, libstdc++) on the first Oxford scan: ../shared/data/authors_reference.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <zlib.h>

#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/io/navtech_png.hpp>

#include "support/data.hpp"

namespace rx = radar_extract;
namespace ex = rx::extractors;

namespace {

constexpr const char* reference_scan = "1547131046353776";
constexpr double range_tolerance_m = 1e-4;

/// One line of the authors' CSV: `row,timestamp_ns,rho_m,phi_rad,x_m,y_m`.
struct authors_point {
  long row = 0;
  double rho = 0.0;
  double x = 0.0;
  double y = 0.0;
};

/// Reads a gzip-compressed CSV of the authors' points; throws naming the file on bad lines.
std::vector<authors_point> read_authors_csv(const std::filesystem::path& path) {
  gzFile f = gzopen(path.string().c_str(), "rb");
  if (f == nullptr) throw std::runtime_error("cannot open " + path.string());
  std::string text;
  char buf[1 << 16];
  int n = 0;
  while ((n = gzread(f, buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
  gzclose(f);
  std::vector<authors_point> out;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    authors_point p;
    long long stamp = 0;
    double phi = 0.0;
    char c1 = 0, c2 = 0, c3 = 0, c4 = 0, c5 = 0;
    std::istringstream ls(line);
    if (!(ls >> p.row >> c1 >> stamp >> c2 >> p.rho >> c3 >> phi >> c4 >> p.x >> c5 >> p.y))
      throw std::runtime_error(path.string() + ":" + std::to_string(number) + ": bad line");
    out.push_back(p);
  }
  return out;
}

/// How many of `ours` pair one-to-one with the authors' points: same azimuth row and range
/// within the tolerance; for CFEAR (row -1: synthetic points) x and y within the tolerance.
std::size_t matched_points(const rx::point_cloud& ours, std::vector<authors_point> theirs) {
  std::vector<authors_point> mine;
  for (const auto& p : ours.points)
    mine.push_back({static_cast<long>(p.azimuth_index), p.range_m, p.x_m, p.y_m});
  const bool synthetic = !theirs.empty() && theirs.front().row < 0;
  if (synthetic)
    for (auto& p : mine) p.row = -1;
  auto key_less = [synthetic](const authors_point& a, const authors_point& b) {
    if (a.row != b.row) return a.row < b.row;
    return synthetic ? a.x < b.x : a.rho < b.rho;
  };
  std::sort(mine.begin(), mine.end(), key_less);
  std::sort(theirs.begin(), theirs.end(), key_less);
  std::vector<bool> used(mine.size(), false);
  std::size_t matched = 0;
  std::size_t lo = 0;
  for (const auto& t : theirs) {
    // Candidates share the row and lie within the tolerance along the sort key.
    while (lo < mine.size() &&
           (mine[lo].row < t.row ||
            (mine[lo].row == t.row && (synthetic ? mine[lo].x : mine[lo].rho) <
                                          (synthetic ? t.x : t.rho) - range_tolerance_m)))
      ++lo;
    for (std::size_t i = lo; i < mine.size() && mine[i].row == t.row; ++i) {
      const auto& m = mine[i];
      if ((synthetic ? m.x : m.rho) > (synthetic ? t.x : t.rho) + range_tolerance_m) break;
      const bool close = synthetic ? std::abs(m.y - t.y) <= range_tolerance_m
                                   : std::abs(m.rho - t.rho) <= range_tolerance_m;
      if (!used[i] && close) {
        used[i] = true;
        ++matched;
        break;
      }
    }
  }
  return matched;
}

struct reference_case {
  const char* name;     ///< registry name
  const char* authors;  ///< the authors' detector name (file stem)
};

constexpr reference_case cases[] = {
    {"kstrong", "kstrongest"},  {"ca", "modified_cacfar_power"},
    {"cago", "cago_cfar"},      {"caso", "caso_cfar"},
    {"os", "oscfar"},           {"tm", "tm_cfar"},
    {"msca", "msca_cfar"},      {"is", "is_cfar"},
    {"vi", "vi_cfar"},          {"bfar", "bfar_pure"},
    {"cen2018", "cen2018"},     {"cen2019", "cen2019"},
    {"cfear", "cfear_kstrong"},
};

}  // namespace

TEST_CASE("as coded equals the authors' code on the first Oxford scan (13 extractors, F1, F2)") {
  const auto ref_dir = rx::test::data_dir("authors_reference");
  const auto oxford = rx::test::data_dir("oxford_tiny");
  if (!ref_dir || !oxford) return;
  // The authors' loader: 0.0432 m/bin forced, offset -0.31 m, encoder azimuths.
  rx::io::navtech_png_options options;
  options.range_resolution = 0.0432;
  options.range_offset = -0.31;
  const auto scan =
      rx::io::read_navtech_png(*oxford / "radar" / (std::string(reference_scan) + ".png"), options);
  for (const char* preset : {"F1", "F2"}) {
    for (const auto& c : cases) {
      const auto file = *ref_dir / reference_scan / preset / (std::string(c.authors) + ".csv.gz");
      REQUIRE_MESSAGE(std::filesystem::exists(file), file.string());
      const auto theirs = read_authors_csv(file);
      const auto x = ex::make_extractor(c.name, std::string("paper-") + preset);
      const auto ours = rx::extract(x, scan.view());
      const std::size_t matched = matched_points(ours, theirs);
      MESSAGE(std::string(c.name) << " " << std::string(preset) << ": ours " << ours.size()
                                  << ", authors " << theirs.size() << ", matched " << matched);
      CHECK_MESSAGE(ours.size() == theirs.size(), std::string(c.name)
                                                      << " " << std::string(preset));
      CHECK_MESSAGE(matched == theirs.size(), std::string(c.name) << " " << std::string(preset));
    }
  }
}
