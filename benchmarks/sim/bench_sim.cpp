// SPDX-License-Identifier: BSD-3-Clause
// Simulating one scan, against a plain per-cell reference measured in the same run.
#include <cmath>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include <radar_extract/sim/dataset.hpp>
#include <radar_extract/sim/detail/tables.hpp>
#include <radar_extract/sim/random.hpp>
#include <radar_extract/sim/sequence.hpp>

namespace sim = radar_extract::sim;

namespace {

sim::sequence& f2_sequence() {
  static sim::sequence seq([] {
    auto spec = sim::dataset("sim-F2").of(sim::split::testing).at(0);
    spec.drive.length_m = 300.0;
    return spec;
  }());
  return seq;
}

// Full model: ray casting, scatterers, smear, noise and quantisation (400 x 3360, F2).
void bm_simulate_scan(benchmark::State& state) {
  auto& seq = f2_sequence();
  sim::simulated_scan s;
  std::size_t k = 10;
  for (auto _ : state) {
    seq.render(k, s);
    benchmark::DoNotOptimize(s.scan.samples().data());
    k = k + 1 < seq.size() ? k + 1 : 10;
  }
  state.counters["cells"] =
      benchmark::Counter(400.0 * 3360.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(bm_simulate_scan)->Unit(benchmark::kMillisecond);

// Plain reference of the per-cell stage alone: for every cell, an exponential noise draw with
// std::log, the noise floor with std::pow, and the byte with std::log10 (the exact rule).
void bm_reference_per_cell(benchmark::State& state) {
  const auto p = sim::profile_f2();
  std::vector<std::uint8_t> out(p.azimuth_count * p.bin_count);
  std::vector<float> signal(out.size(), 0.0F);
  std::uint64_t scan = 0;
  for (auto _ : state) {
    for (std::size_t a = 0; a < p.azimuth_count; ++a) {
      sim::random_stream rng(sim::hash_counters(1, scan, a));
      for (std::size_t j = 0; j < p.bin_count; ++j) {
        const double r = static_cast<double>(j) * p.range_resolution_m + p.range_offset_m;
        const double mean = std::pow(10.0, p.noise_level_byte(r) / 20.0);
        const double power =
            mean * rng.exponential() + static_cast<double>(signal[a * p.bin_count + j]);
        out[a * p.bin_count + j] = sim::detail::quantiser::exact(power);
      }
    }
    benchmark::DoNotOptimize(out.data());
    ++scan;
  }
  state.counters["cells"] =
      benchmark::Counter(400.0 * 3360.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(bm_reference_per_cell)->Unit(benchmark::kMillisecond);

// The same per-cell stage with the simulator's tables (exponential inverse CDF, quantiser).
void bm_tables_per_cell(benchmark::State& state) {
  const auto p = sim::profile_f2();
  std::vector<std::uint8_t> out(p.azimuth_count * p.bin_count);
  std::vector<float> signal(out.size(), 0.0F);
  std::vector<float> noise(p.bin_count);
  for (std::size_t j = 0; j < p.bin_count; ++j)
    noise[j] = static_cast<float>(std::pow(
        10.0, p.noise_level_byte(static_cast<double>(j) * p.range_resolution_m + p.range_offset_m) /
                  20.0));
  const auto& expo = sim::detail::exponential_table();
  const auto& q = sim::detail::quantiser::instance();
  std::uint64_t scan = 0;
  for (auto _ : state) {
    for (std::size_t a = 0; a < p.azimuth_count; ++a) {
      sim::random_stream rng(sim::hash_counters(1, scan, a));
      std::size_t j = 0;
      while (j < p.bin_count) {
        std::uint64_t bits = rng.next_u64();
        for (int k = 0; k < 5 && j < p.bin_count; ++k, ++j) {
          const float power = noise[j] * expo[bits & 0xFFFU] + signal[a * p.bin_count + j];
          bits >>= 12U;
          out[a * p.bin_count + j] = q.byte_of(power);
        }
      }
    }
    benchmark::DoNotOptimize(out.data());
    ++scan;
  }
  state.counters["cells"] =
      benchmark::Counter(400.0 * 3360.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(bm_tables_per_cell)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
