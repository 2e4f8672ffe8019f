#!/usr/bin/env bash
# The tuning protocol on a tiny grid: K-strongest's k over the short simulated F2 training
# sequence, coarse then fine. The chosen k must be the lowest mean ATE of every grid point
# the two stages tried (read back from the tuning CSVs), and the report must show the paper
# and the tuned parameters on the testing sequence.
# Usage: check_tuning.sh COMPARE_EXTRACTORS OUT_DIR
set -euo pipefail
exe=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
cat > "$out/ranges.json" <<'JSON'
{"F2": {"kstrong": {"k": {"coarse": [1, 3, 6], "fine": 3, "integer": true}}}}
JSON
"$exe" --dataset sim-F2-short --extractors kstrong --tune --ranges "$out/ranges.json" \
  --quiet --out "$out/study" > "$out/tune.log" 2>&1 || { cat "$out/tune.log"; exit 1; }
coarse=$out/study/tuning_F2_kstrong_coarse.csv
fine=$out/study/tuning_F2_kstrong_fine.csv
[ -f "$coarse" ] && [ -f "$fine" ] || { echo "FAIL: tuning CSVs missing"; exit 1; }
[ "$(tail -n +2 "$coarse" | wc -l)" -eq 3 ] || { echo "FAIL: the coarse grid is not 3 points"; exit 1; }
# the minimum over both stages (k, score), first one on ties
best=$(tail -q -n +2 "$coarse" "$fine" | awk -F, '$2 != "failed" && (n == 0 || $2 < b) {b = $2; k = $1; n = 1} END {print k}')
chosen=$(sed -n 's/^tuned F2 kstrong: k=\([0-9]*\) .*/\1/p' "$out/tune.log")
echo "grid minimum k=$best, chosen k=$chosen"
[ -n "$chosen" ] && [ "$chosen" = "$best" ] || { echo "FAIL: the chosen k is not the grid minimum"; cat "$out/tune.log"; exit 1; }
grep -q "^| kstrong | paper-F2 |" "$out/study/report.md" || { echo "FAIL: no paper row"; exit 1; }
grep -q "^| kstrong | tuned: k=$chosen |" "$out/study/report.md" || { echo "FAIL: no tuned row"; exit 1; }
echo "PASS: the chosen parameters are the grid minimum; paper and tuned both reported"
