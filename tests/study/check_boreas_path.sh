#!/usr/bin/env bash
# The study on Boreas-layout data: the short simulated F2 testing sequence written to disk by
# `simulate` and read back through `--dataset boreas:DIR` must give the same KITTI figures,
# points and flagged counts as the built-in dataset on the same scans.
# Usage: check_boreas_path.sh COMPARE_EXTRACTORS SIMULATE OUT_DIR
set -euo pipefail
exe=$1
simulate=$2
out=$3
rm -rf "$out"
mkdir -p "$out"
"$simulate" --dataset sim-F2-short --sequence sim-F2-short-test-0 --out "$out/boreas" --quiet \
  > "$out/simulate.log" 2>&1 || { cat "$out/simulate.log"; exit 1; }
args=(--extractors kstrong,cen2018 --quiet)
"$exe" --dataset sim-F2-short "${args[@]}" --out "$out/builtin" > "$out/builtin.log" 2>&1
"$exe" --dataset "boreas:$out/boreas" "${args[@]}" --out "$out/disk" > "$out/disk.log" 2>&1
# extractor, sequence-or-average, t_err, r_err, points, flagged (not dataset/runtime columns)
figures() { tail -n +2 "$1" | cut -d, -f2,5,6,10,11; }
[ "$(figures "$out/builtin/report.csv" | wc -l)" -eq "$(figures "$out/disk/report.csv" | wc -l)" ] \
  || { echo "FAIL: the two reports have different rows"; exit 1; }
# t_err and r_err within 1e-4 relative (ground truth goes through a CSV file on disk), points
# and flagged scans exact
paste -d, <(figures "$out/builtin/report.csv") <(figures "$out/disk/report.csv") | awk -F, '
  function off(a, b) { d = a - b; if (d < 0) d = -d; return d > 1e-4 * (a < 0 ? -a : a) + 1e-9 }
  { printf "%-8s built-in %s/%s, boreas %s/%s, points %s/%s\n", $1, $2, $3, $7, $8, $4, $9
    if ($1 != $6 || $2 == "" || off($2, $7) || off($3, $8) || $4 != $9 || $5 != $10) bad = 1 }
  END { exit bad }' \
  || { echo "FAIL: the Boreas path gives other figures than the built-in dataset"; exit 1; }
echo "PASS: boreas:DIR and the built-in dataset agree on the same scans"
