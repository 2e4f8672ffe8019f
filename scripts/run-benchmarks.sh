#!/usr/bin/env bash
# Runs every benchmark program (Release build) and prints the summary table of
# docs/performance.md: each fast path next to the reference measured in the same run.
# Usage: bash scripts/run-benchmarks.sh [BUILD_DIR] [REPETITIONS] [RUNS]
#   BUILD_DIR defaults to build/gcc (the Release build scripts/test-all.sh makes).
#   RUNS (default 3) whole runs of all five programs, one after another; the table gives the
#   median over the runs and each fast time's range (a shared VM's speed drifts over minutes).
# Needs ../shared/data (or RADAR_EXTRACT_DATA) for the real Oxford scan; run it on an idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/gcc}
reps=${2:-3}
count=${3:-3}
export RADAR_EXTRACT_DATA=${RADAR_EXTRACT_DATA:-$(cd .. && pwd)/shared/data}
folders=()
run() {  # run FOLDER NAME PROGRAM
  local program="$build/benchmarks/$3"
  [ -x "$program" ] || { echo "missing $program: build the benchmarks first" >&2; exit 1; }
  "$program" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_format=json --benchmark_out="$1/$2.json" --benchmark_out_format=json > /dev/null
}
for i in $(seq 1 "$count"); do
  out=out/benchmarks/run$i
  mkdir -p "$out"
  echo "run $i of $count ($reps repetitions each): cfar, extractors, sim, odometry, all rows..." >&2
  run "$out" cfar cfar/radar_extract_cfar_bench
  run "$out" extractors extractors/extractors_benchmark
  run "$out" sim sim/bench_sim
  run "$out" odometry odometry/odometry_benchmark
  run "$out" all_rows extractors/all_rows_benchmark
  folders+=("$out")
done
# Instructions per scan of the CFAR rows (callgrind; independent of the machine's load).
counter="$build/benchmarks/extractors/instructions_per_scan"
if command -v valgrind > /dev/null && [ -x "$counter" ]; then
  echo "instructions per scan (callgrind, 3 scans per row)..." >&2
  csv=out/benchmarks/run1/instructions.csv
  echo "row,instructions_per_scan" > "$csv"
  for name in ca cago caso is vi os tm msca bfar; do
    for preset in paper-F1 paper-F2; do
      for mode in as_coded paper; do
        valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file=out/benchmarks/cg.out \
          "$counter" "$name" "$preset" "$mode" 3 > out/benchmarks/cg.txt 2> /dev/null
        total=$(sed -n 's/^totals: //p' out/benchmarks/cg.out)
        scans=$(sed -n 's/^scans=\([0-9]*\).*/\1/p' out/benchmarks/cg.txt)
        echo "$name/$preset/$mode,$((total / scans))" >> "$csv"
      done
    done
  done
  rm -f out/benchmarks/cg.out out/benchmarks/cg.txt
else
  echo "valgrind or $counter missing: no instruction counts" >&2
fi
python3 scripts/benchmark_summary.py "${folders[@]}"
