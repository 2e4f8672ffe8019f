#!/usr/bin/env bash
# Whole-scan throughput of `extract` for a pipeline user: a folder of SCANS Oxford scans (the 11
# of oxford_tiny repeated as symlinks) extracted with 1 thread and with THREADS threads (scans in
# parallel), wall time of each and the speed-up; the two CSVs must be identical.
# Usage: bash scripts/extract-throughput.sh [BUILD_DIR] [SCANS] [THREADS] [EXTRACTOR] [PRESET]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/gcc}
count=${2:-1000}
threads=${3:-$(nproc)}
name=${4:-ca}
preset=${5:-paper-F2}
data=${RADAR_EXTRACT_DATA:-$(cd .. && pwd)/shared/data}
extract="$build/examples/extract/extract"
[ -x "$extract" ] || { echo "missing $extract: build the examples first" >&2; exit 1; }
scans=("$data"/oxford_tiny/radar/*.png)
[ -e "${scans[0]}" ] || { echo "no Oxford scans under $data/oxford_tiny/radar" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/folder/radar"
for i in $(seq 0 $((count - 1))); do
  ln -s "${scans[$((i % ${#scans[@]}))]}" "$work/folder/radar/$(printf '%06d' "$i").png"
done
seconds() {  # seconds THREADS OUT
  local start end
  start=$(date +%s.%N)
  "$extract" --extractor "$name" --preset "$preset" --threads "$1" --out "$2" "$work/folder" \
    > /dev/null
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }'
}
one=$(seconds 1 "$work/one.csv")
many=$(seconds "$threads" "$work/many.csv")
cmp -s "$work/one.csv" "$work/many.csv" || { echo "outputs differ" >&2; exit 1; }
awk -v n="$name" -v p="$preset" -v c="$count" -v o="$one" -v t="$threads" -v m="$many" 'BEGIN {
  printf "%s %s, %d scans: 1 thread %.2f s (%.2f ms per scan), %d threads %.2f s: %.2fx\n",
         n, p, c, o, 1000 * o / c, t, m, o / m }'
