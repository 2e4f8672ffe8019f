// SPDX-License-Identifier: BSD-3-Clause
// K-strongest, Cen 2018, Cen 2019 and CFEAR on one real Oxford scan (2-80 m, Table I presets,
// single thread), each next to its plain reference port, in one run. Without the shared data a
// seeded synthetic scan of the same size is used and a note is printed.
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include <benchmark/benchmark.h>
#include <fmt/core.h>

#include <radar_extract/extractors/presets.hpp>
#include <radar_extract/io/navtech_png.hpp>

#include "extractors/reference/cen2018.hpp"
#include "extractors/reference/cen2019.hpp"
#include "extractors/reference/cfear.hpp"
#include "extractors/reference/k_strongest.hpp"
#include "support/data_files.hpp"

namespace rx = radar_extract;
namespace ex = rx::extractors;
using rx::cfar::dataset;

namespace {

rx::polar_scan<std::uint8_t> load_scan() {
  const auto root = rx::test::data_root();
  const auto files = rx::test::sorted_png_files(root / "oxford_tiny" / "radar");
  if (!files.empty()) {
    fmt::print("extractors benchmark: real Oxford scan {}\n", files.front().string());
    return rx::io::read_navtech_png(files.front());
  }
  fmt::print("extractors benchmark: NOTE real data not found under {}; using a synthetic scan\n",
             root.string());
  rx::polar_scan<std::uint8_t> scan(400, 3768, 0.0432);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(60.0, 10.0);
  for (auto& v : scan.samples()) v = static_cast<std::uint8_t>(std::clamp(noise(rng), 0.0, 255.0));
  for (std::size_t a = 0; a < 400; ++a) {
    scan.timestamps_us()[a] = static_cast<std::int64_t>(a) * 625;
    for (std::size_t t = 0; t < 8; ++t) scan.at(a, 200 + 200 * t) = 230;
  }
  return scan;
}

const rx::polar_scan<std::uint8_t>& scan() {
  static const auto s = load_scan();
  return s;
}

template <class F>
void run(benchmark::State& state, F&& f) {
  std::size_t points = 0;
  for (auto _ : state) {
    auto cloud = f();
    points = cloud.size();
    benchmark::DoNotOptimize(cloud.points.data());
  }
  state.counters["points"] = static_cast<double>(points);
}

void fast_kstrong(benchmark::State& s) {
  const auto x = ex::presets::kstrong(dataset::f1);
  run(s, [&] { return rx::extract(x, scan().view()); });
}
void reference_kstrong(benchmark::State& s) {
  const auto x = ex::presets::kstrong(dataset::f1);
  run(s, [&] { return rx::test::reference::k_strongest(scan().view(), x, false); });
}
void fast_cen2018(benchmark::State& s) {
  const auto x = ex::presets::c18(dataset::f1);
  run(s, [&] { return rx::extract(x, scan().view()); });
}
void reference_cen2018(benchmark::State& s) {
  const auto x = ex::presets::c18(dataset::f1);
  run(s, [&] { return rx::test::reference::cen2018(scan().view(), x); });
}
void fast_cen2019(benchmark::State& s) {
  const auto x = ex::presets::c19(dataset::f1);
  run(s, [&] { return rx::extract(x, scan().view()); });
}
void reference_cen2019(benchmark::State& s) {
  const auto x = ex::presets::c19(dataset::f1);
  run(s, [&] { return rx::test::reference::cen2019(scan().view(), x); });
}
void fast_cfear(benchmark::State& s) {
  const auto x = ex::presets::cfear_filter(dataset::f1);
  run(s, [&] { return rx::extract(x, scan().view()); });
}
void reference_cfear(benchmark::State& s) {
  const auto x = ex::presets::cfear_filter(dataset::f1);
  run(s, [&] { return rx::test::reference::cfear(scan().view(), x); });
}

}  // namespace

BENCHMARK(fast_kstrong)->Unit(benchmark::kMillisecond);
BENCHMARK(reference_kstrong)->Unit(benchmark::kMillisecond);
BENCHMARK(fast_cen2018)->Unit(benchmark::kMillisecond);
BENCHMARK(reference_cen2018)->Unit(benchmark::kMillisecond);
BENCHMARK(fast_cen2019)->Unit(benchmark::kMillisecond);
BENCHMARK(reference_cen2019)->Unit(benchmark::kMillisecond);
BENCHMARK(fast_cfear)->Unit(benchmark::kMillisecond);
BENCHMARK(reference_cfear)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
