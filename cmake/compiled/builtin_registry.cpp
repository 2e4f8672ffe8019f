// SPDX-License-Identifier: BSD-3-Clause
// registry::builtin() compiled once for the project's own programs, tests and benchmarks
// (cmake/radar_extract_compiled.cmake); compiled with RADAR_EXTRACT_SEPARATE_BUILTIN_REGISTRY.
#include <radar_extract/extractors/builtin_registry.hpp>
