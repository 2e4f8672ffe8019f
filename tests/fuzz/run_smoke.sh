#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build for a bounded time and fails on any crash.
#   tests/fuzz/run_smoke.sh BUILD_DIR SECONDS
# BUILD_DIR is a build configured with -DCMAKE_CXX_COMPILER=clang++
# -DRADAR_EXTRACT_BUILD_FUZZERS=ON (this script builds the fuzz targets in it).
set -euo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: $0 BUILD_DIR SECONDS" >&2
  exit 2
fi
build=$1
seconds=$2
cmake --build "$build" --target radar_extract_fuzzers -j2
fuzz_dir="$build/tests/fuzz"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for name in navtech_png pose_text parameters scene_json; do
  exe="$fuzz_dir/fuzz_$name"
  seeds="$fuzz_dir/seeds/$name"
  [[ -x "$exe" ]] || { echo "missing fuzzer $exe" >&2; exit 1; }
  mkdir -p "$work/$name/corpus" "$work/$name/artifacts"
  echo "== fuzz_$name for ${seconds}s (seeds: $(ls "$seeds" | wc -l) files)"
  # New inputs go to a scratch corpus so the seed folder stays as generated.
  if ! "$exe" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=65536 \
      -print_final_stats=1 -artifact_prefix="$work/$name/artifacts/" \
      "$work/$name/corpus" "$seeds" >"$work/$name/log" 2>&1; then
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
