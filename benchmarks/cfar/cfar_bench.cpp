// SPDX-License-Identifier: BSD-3-Clause
// Every CFAR variant (F2 preset, as coded) against the plain port of the authors' code, on
// one real Oxford scan (400 azimuths, gate 2-80 m), single thread. Falls back to a seeded
// synthetic scan of the same shape when the data folder is absent.
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/core.h>

#include <radar_extract/cfar/presets.hpp>
#include <radar_extract/io/navtech_png.hpp>

#include "cfar/reference/as_coded.hpp"
#include "cfar/reference/scans.hpp"
#include "support/data_files.hpp"

namespace cfar = radar_extract::cfar;
namespace ref = radar_extract::test::as_coded;

namespace {

const radar_extract::polar_scan<std::uint8_t>& bench_scan() {
  static const radar_extract::polar_scan<std::uint8_t> scan = [] {
    const auto dir = radar_extract::test::data_root() / "oxford_tiny" / "radar";
    const auto files = radar_extract::test::sorted_png_files(dir);
    if (!files.empty()) {
      fmt::print("cfar_bench: real Oxford scan {}\n", files.front().filename().string());
      return radar_extract::io::read_navtech_png(files.front());
    }
    fmt::print("cfar_bench: NOTE real data not found at {}; using a synthetic 400x3768 scan\n",
               dir.string());
    return radar_extract::test::radar_like_scan(400, 3768, 0.0432, 0.0, 1U);
  }();
  return scan;
}

template <class Detector>
void fast(benchmark::State& state, Detector d) {
  const auto view = bench_scan().view();
  radar_extract::point_cloud cloud;
  cloud.reserve(20000);
  for (auto _ : state) {
    cloud.clear();
    d.extract(view, cloud);
    benchmark::DoNotOptimize(cloud.points.data());
  }
  state.counters["points"] = static_cast<double>(cloud.size());
}

void plain(benchmark::State& state, ref::kind k, ref::params p) {
  const auto view = bench_scan().view();
  for (auto _ : state) {
    auto cloud = ref::run(k, p, view);
    benchmark::DoNotOptimize(cloud.points.data());
  }
}

ref::params params_for(ref::kind k) {
  ref::params p;
  switch (k) {
    case ref::kind::ca:
      p.threshold = 55;
      break;
    case ref::kind::cago:
      p.threshold = 50;
      break;
    case ref::kind::caso:
      p.threshold = 3700;
      break;
    case ref::kind::is:
      p.threshold = 5;
      p.alpha = 0.003;
      break;
    case ref::kind::vi:
      p.threshold = 2000;
      break;
    case ref::kind::os:
      p.threshold = 1000;
      break;
    case ref::kind::tm:
      p.threshold = 1050;
      p.n1 = 44;
      break;
    case ref::kind::msca:
      p.threshold = 400;
      p.m = 10;
      break;
    case ref::kind::bfar:
      p.threshold = 12.5;
      p.static_threshold = 0.3;
      break;
  }
  return p;
}

constexpr auto f2 = cfar::dataset::f2;

}  // namespace

#define RADAR_EXTRACT_CFAR_BENCH(name, variant, preset)                                    \
  BENCHMARK_CAPTURE(fast, name, cfar::presets::preset(f2))->Unit(benchmark::kMillisecond); \
  BENCHMARK_CAPTURE(plain, name, ref::kind::variant, params_for(ref::kind::variant))       \
      ->Unit(benchmark::kMillisecond)

RADAR_EXTRACT_CFAR_BENCH(ca, ca, ca);
RADAR_EXTRACT_CFAR_BENCH(cago, cago, cago);
RADAR_EXTRACT_CFAR_BENCH(caso, caso, caso);
RADAR_EXTRACT_CFAR_BENCH(is, is, is);
RADAR_EXTRACT_CFAR_BENCH(vi, vi, vi);
RADAR_EXTRACT_CFAR_BENCH(os, os, os);
RADAR_EXTRACT_CFAR_BENCH(tm, tm, tm);
RADAR_EXTRACT_CFAR_BENCH(msca, msca, msca);
RADAR_EXTRACT_CFAR_BENCH(bfar, bfar, bfar);

BENCHMARK_MAIN();
