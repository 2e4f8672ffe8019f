// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// A cache hint for kernels that stream a scan's rows: the benchmark's scans (and a pipeline's,
// once decoded) are often not in the cache, and a row's first bytes otherwise wait on memory
// before the hardware prefetcher follows the row.
#include <cstddef>
#include <cstdint>

namespace radar_extract::detail::simd {

/// Bytes per cache line of the x86-64 and ARMv8 cores the library targets.
inline constexpr std::size_t cache_line = 64;

/// Asks the cache for the bytes [p, p + n), one request per cache line. A hint only: it reads
/// nothing (a null or unreadable address is allowed) and changes no result.
inline void prefetch(const void* p, std::size_t n) noexcept {
#if defined(__GNUC__) || defined(__clang__)
  const auto* b = static_cast<const std::uint8_t*>(p);
  for (std::size_t i = 0; i < n; i += cache_line) __builtin_prefetch(b + i);
#else
  static_cast<void>(p);
  static_cast<void>(n);
#endif
}

}  // namespace radar_extract::detail::simd
