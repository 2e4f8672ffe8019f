// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The library's one SIMD toolkit. Every vector kernel of the library is written once over
// `simd::batch<T>` = `xsimd::batch<T, simd::arch>` (Debian's xsimd 8.1), with a scalar tail
// doing the same operations in the same order; the few operations xsimd 8.1 lacks are written
// once here (bits.hpp, bytes.hpp).
//
// `arch` is xsimd's default architecture of the translation unit: SSE2 in the library's
// baseline x86-64 build (no -march flag: users' binaries run on any x86-64), AVX2 when a user
// compiles with -mavx2 / -march=native. xsimd 8.1 declares its AVX2 batch types only when the
// TU is compiled with __AVX2__, so a `target("avx2")` function cannot hold one: the few AVX2
// variants that measurably pay (Cen 2018's blur, bound, band screen and extrema ladder,
// extractors/detail/simd.hpp; K-strongest's group maxima and byte masks,
// extractors/detail/byte_group_maxima.hpp and byte_masks.hpp; the CA family's four-row
// running sums, cfar/detail/running_sum_rows.hpp) are written in intrinsics and chosen at run time
// (cpu_has_avx2_fma, path::best); every other kernel has its batch loop only
// (docs/performance.md, "SIMD").
#include <cstddef>

#include <xsimd/xsimd.hpp>

namespace radar_extract::detail::simd {

/// The architecture of every kernel's batches.
using arch = xsimd::default_arch;

/// A batch of T on `arch`.
template <class T>
using batch = xsimd::batch<T, arch>;

/// The 128-bit architecture (SSE2 on x86-64), for kernels whose width is part of their
/// design: the 16-byte block screens and the kernels that keep a (value, square) pair of
/// doubles in one register.
#if XSIMD_WITH_SSE2
using arch128 = xsimd::sse2;
#else
using arch128 = arch;
#endif

/// A batch of T on `arch128`.
template <class T>
using batch128 = xsimd::batch<T, arch128>;

/// The lanes of a batch of T on `arch`.
template <class T>
inline constexpr std::size_t lanes = batch<T>::size;

/// Which loop of a kernel runs: the run-time best (an AVX2 variant where the kernel has one
/// and the CPU runs it, else the batch loop), the batch loop (then the scalar tail), or the
/// scalar tail over the whole range. Kernels default to the best; tests compare all three.
enum class path { scalar, vector, best };

}  // namespace radar_extract::detail::simd
