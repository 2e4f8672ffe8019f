#!/usr/bin/env bash
# Everything CI checks, in order: dependencies, a warnings-as-errors g++ build of the library,
# tests, examples and benchmarks with the full test suite (package consumer tests included),
# a clang ASan+UBSan build running the tests, bounded libFuzzer smoke runs, and clang-format.
# Usage: bash scripts/test-all.sh            (from the repository root)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
jobs=${RADAR_EXTRACT_JOBS:-$(nproc)}
fuzz_seconds=${RADAR_EXTRACT_FUZZ_SECONDS:-10}
start=$(date +%s)
step() { printf '\n=== %s (%ds elapsed)\n' "$*" $(( $(date +%s) - start )); }

step "dependencies"
bash scripts/install-deps.sh

step "clang-format check"
git ls-files '*.hpp' '*.cpp' | xargs clang-format --dry-run --Werror

mkdir -p build
step "g++ build, warnings as errors (Release)"
cmake -S . -B build/gcc -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=g++ \
  -DRADAR_EXTRACT_WERROR=ON > build/gcc-configure.log || { cat build/gcc-configure.log; exit 1; }
cmake --build build/gcc -j "$jobs"

step "g++ tests (all, including package consumers)"
ctest --test-dir build/gcc -j "$jobs" --output-on-failure

# The sanitizer build covers the library through its tests; the examples ran in the g++ build.
# No Python module there: an ASan extension does not load in a plain interpreter.
# -gline-tables-only instead of Debug's -g: reports keep their file:line frames, the build
# takes 5-15 % less CPU (no variable and type debug info; docs/design.md, "CI").
step "clang ASan+UBSan build (Debug)"
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="$sanitize" -DCMAKE_EXE_LINKER_FLAGS="$sanitize" \
  -DCMAKE_CXX_FLAGS_DEBUG="-gline-tables-only" \
  -DRADAR_EXTRACT_WERROR=ON -DRADAR_EXTRACT_BUILD_BENCHMARKS=OFF -DRADAR_EXTRACT_BUILD_EXAMPLES=OFF \
  -DRADAR_EXTRACT_BUILD_PYTHON=OFF -DRADAR_EXTRACT_BUILD_FUZZERS=ON > build/asan-configure.log || { cat build/asan-configure.log; exit 1; }
cmake --build build/asan -j "$jobs"

# Three whole-sequence cases take 300 of the sanitizer pass's ~700 test-seconds (unoptimised,
# instrumented code runs them ~20x slower than Release): they run in the g++ pass above, and the
# code they drive (simulator, readers, writers, odometry) runs here through its own layer tests.
asan_skip="simulate-to-disk-then-boreas|injected bad scans are flagged|one sim sequence numbering"
step "clang ASan+UBSan tests"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/asan -j "$jobs" --output-on-failure -LE "package|long" -E "$asan_skip"

if [ -x tests/fuzz/run_smoke.sh ] || [ -f tests/fuzz/run_smoke.sh ]; then
  step "fuzz smoke runs (${fuzz_seconds}s each, $jobs at a time)"
  bash tests/fuzz/run_smoke.sh build/asan "$fuzz_seconds" "$jobs"
fi

step "all checks passed"
