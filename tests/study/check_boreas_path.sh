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
paste -d'|' <(figures "$out/builtin/report.csv") <(figures "$out/disk/report.csv")
diff <(figures "$out/builtin/report.csv") <(figures "$out/disk/report.csv") \
  || { echo "FAIL: the Boreas path gives other figures than the built-in dataset"; exit 1; }
echo "PASS: boreas:DIR and the built-in dataset agree on the same scans"
