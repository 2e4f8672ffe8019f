#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build for a bounded time and fails on any crash.
#   tests/fuzz/run_smoke.sh BUILD_DIR SECONDS [PARALLEL]
# BUILD_DIR is a build configured with -DCMAKE_CXX_COMPILER=clang++
# -DRADAR_EXTRACT_BUILD_FUZZERS=ON (this script builds the fuzz targets in it). PARALLEL
# fuzzers run at once (default: the number of cores), each for its full SECONDS on one core;
# the reports follow in a fixed order.
set -euo pipefail
if [[ $# -lt 2 || $# -gt 3 ]]; then
  echo "usage: $0 BUILD_DIR SECONDS [PARALLEL]" >&2
  exit 2
fi
build=$1
seconds=$2
parallel=${3:-$(nproc)}
cmake --build "$build" --target radar_extract_fuzzers -j2
fuzz_dir="$build/tests/fuzz"
work=$(mktemp -d)
# No fuzzer outlives the script: each one's pid is kept, and a stop or an early exit kills them
# (killing the background subshells alone would leave the fuzzers they wait on running).
stop_fuzzers() {
  local pid_file
  for pid_file in "$work"/*/pid; do
    [[ -e "$pid_file" ]] && { kill "$(cat "$pid_file")" 2>/dev/null || true; }
  done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap stop_fuzzers EXIT
trap 'exit 143' TERM
trap 'exit 130' INT
names=(navtech_png pose_text parameters scene_json)
# One fuzzer; its exit code in $work/NAME/rc.
fuzz() {
  local name=$1 exe="$fuzz_dir/fuzz_$1" seeds="$fuzz_dir/seeds/$1" rc=0
  # New inputs go to a scratch corpus so the seed folder stays as generated.
  "$exe" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$work/$name/artifacts/" \
    "$work/$name/corpus" "$seeds" >"$work/$name/log" 2>&1 &
  echo $! >"$work/$name/pid"
  wait $! || rc=$?
  echo "$rc" >"$work/$name/rc"
}
for name in "${names[@]}"; do
  [[ -x "$fuzz_dir/fuzz_$name" ]] || { echo "missing fuzzer $fuzz_dir/fuzz_$name" >&2; exit 1; }
  mkdir -p "$work/$name/corpus" "$work/$name/artifacts"
done
running=0
for name in "${names[@]}"; do
  if ((running >= parallel)); then
    wait -n || true
    running=$((running - 1))
  fi
  fuzz "$name" &
  running=$((running + 1))
done
wait
status=0
for name in "${names[@]}"; do
  echo "== fuzz_$name for ${seconds}s (seeds: $(ls "$fuzz_dir/seeds/$name" | wc -l) files)"
  if [[ "$(cat "$work/$name/rc" 2>/dev/null)" != 0 ]]; then
    echo "fuzz_$name FAILED:" >&2
    tail -n 60 "$work/$name/log" >&2
    for f in "$work/$name/artifacts"/*; do
      [[ -e "$f" ]] && { echo "crashing input (base64):" >&2; base64 "$f" | head -c 4000 >&2; echo >&2; }
    done
    status=1
  else
    grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$work/$name/log" | tail -n 2
  fi
done
exit $status
