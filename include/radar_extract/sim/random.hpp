// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

/// Deterministic random numbers for the simulator. Every draw is a pure function of a seed
/// and counters, so the same seed gives the same bytes on every platform and standard library
/// (std::normal_distribution and friends are implementation-defined, so they are not used).
namespace radar_extract::sim {

/// SplitMix64 finaliser: a bijective 64-bit mixer with good avalanche.
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t z) noexcept {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

/// Counter-based hash of a seed and up to three counters (scan, azimuth, object, ...).
[[nodiscard]] constexpr std::uint64_t hash_counters(std::uint64_t seed, std::uint64_t a,
                                                    std::uint64_t b = 0,
                                                    std::uint64_t c = 0) noexcept {
  return mix64(mix64(mix64(seed ^ mix64(a)) ^ (b * 0xD1B54A32D192ED03ULL)) ^
               (c * 0x8CB92BA72F3D8DD7ULL));
}

/// @brief A small sequential generator (SplitMix64 stream) with the distributions the
/// simulator needs. Construct one per independent stream from `hash_counters`.
class random_stream {
 public:
  /// A stream whose whole output is fixed by `seed`.
  explicit constexpr random_stream(std::uint64_t seed) noexcept : state_(seed) {}

  /// The next 64 random bits.
  constexpr std::uint64_t next_u64() noexcept {
    state_ += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  /// Advances the stream by `n` draws of `next_u64`, exactly as `n` calls would (SplitMix64's
  /// state is a counter).
  constexpr void skip(std::uint64_t n) noexcept { state_ += n * 0x9E3779B97F4A7C15ULL; }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>(next_u64() >> 11U) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n) (n > 0).
  std::uint64_t below(std::uint64_t n) noexcept { return next_u64() % n; }
  /// True with probability p.
  bool bernoulli(double p) noexcept { return uniform() < p; }
  /// Standard normal (Box-Muller; not for hot loops).
  double normal() noexcept {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  /// Normal with mean m and standard deviation s.
  double normal(double m, double s) noexcept { return m + s * normal(); }
  /// Exponential with unit mean.
  double exponential() noexcept { return -std::log(1.0 - uniform()); }

 private:
  std::uint64_t state_;
};

}  // namespace radar_extract::sim
