#!/usr/bin/env bash
# Runs every benchmark program (Release build) and prints the summary table of
# docs/performance.md: each fast path next to the reference measured in the same run.
# Usage: bash scripts/run-benchmarks.sh [BUILD_DIR] [REPETITIONS]
#   BUILD_DIR defaults to build/gcc (the Release build scripts/test-all.sh makes).
# Needs ../shared/data (or RADAR_EXTRACT_DATA) for the real Oxford scan; run it on an idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/gcc}
reps=${2:-3}
export RADAR_EXTRACT_DATA=${RADAR_EXTRACT_DATA:-$(cd .. && pwd)/shared/data}
out=out/benchmarks
mkdir -p "$out"
run() {  # run NAME PROGRAM
  local program="$build/benchmarks/$2"
  [ -x "$program" ] || { echo "missing $program: build the benchmarks first" >&2; exit 1; }
  echo "running $1 ($reps repetitions)..." >&2
  "$program" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_format=json --benchmark_out="$out/$1.json" --benchmark_out_format=json > /dev/null
}
run cfar cfar/radar_extract_cfar_bench
run extractors extractors/extractors_benchmark
run sim sim/bench_sim
run odometry odometry/odometry_benchmark
python3 scripts/benchmark_summary.py "$out"
