// SPDX-License-Identifier: BSD-3-Clause
#pragma once

namespace radar_extract::detail::simd {

/// Whether this CPU runs AVX2 and FMA (checked once).
[[nodiscard]] inline bool cpu_has_avx2_fma() noexcept {
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
#else
  return false;
#endif
}

/// Whether this CPU runs AVX-512F (checked once).
[[nodiscard]] inline bool cpu_has_avx512f() noexcept {
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
  static const bool yes = __builtin_cpu_supports("avx512f");
  return yes;
#else
  return false;
#endif
}

/// Whether this CPU runs AVX-512 BW, VBMI (byte permutes), VBMI2 (byte and word compress),
/// BMI, BMI2 and POPCNT, every feature the target attribute of K-strongest's tagged replay
/// turns on (extractors/detail/byte_tagged_replay.hpp); checked once.
[[nodiscard]] inline bool cpu_has_avx512_vbmi2() noexcept {
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
  static const bool yes = __builtin_cpu_supports("avx512bw") &&
                          __builtin_cpu_supports("avx512vbmi") &&
                          __builtin_cpu_supports("avx512vbmi2") && __builtin_cpu_supports("bmi") &&
                          __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("popcnt");
  return yes;
#else
  return false;
#endif
}

}  // namespace radar_extract::detail::simd
