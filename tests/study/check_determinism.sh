#!/usr/bin/env bash
# Determinism and resumption of the study engine: the same small study on 1 and on 2 threads
# gives the same report.csv (every column but the measured runtimes), and a re-run with the
# same arguments runs no unit and writes the same figures again; removing one unit's result
# re-runs exactly that unit.
# Usage: check_determinism.sh COMPARE_EXTRACTORS OUT_DIR
set -euo pipefail
exe=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
args=(--dataset sim-F2-short,sim-F1-short --extractors kstrong,cfear,ca --max-frames 70 --quiet)
"$exe" "${args[@]}" --threads 1 --out "$out/one" > "$out/one.log" 2>&1
"$exe" "${args[@]}" --threads 2 --out "$out/two" > "$out/two.log" 2>&1
strip() { cut -d, -f1-6,10-11 "$1"; }  # drop runtime_ms_mean/median/p95 (columns 7-9)
diff <(strip "$out/one/report.csv") <(strip "$out/two/report.csv") \
  || { echo "FAIL: 1 and 2 threads differ"; exit 1; }
rows=$(wc -l < "$out/one/report.csv")
[ "$rows" -eq 13 ] || { echo "FAIL: expected 12 rows and a header, got $rows lines"; exit 1; }

"$exe" "${args[@]}" --threads 2 --out "$out/one" > "$out/rerun.log" 2>&1
grep -q "study: 6 unit(s), 6 stored, 0 to run" "$out/rerun.log" \
  || { echo "FAIL: the re-run ran units again"; cat "$out/rerun.log"; exit 1; }
cp "$out/one/report.csv" "$out/first.csv"
rm "$(ls "$out"/one/units/sim-F1-short-test-0_cfear_*.unit)"
"$exe" "${args[@]}" --threads 2 --out "$out/one" > "$out/resume.log" 2>&1
grep -q "study: 6 unit(s), 5 stored, 1 to run" "$out/resume.log" \
  || { echo "FAIL: the resumed run did not redo exactly the missing unit"; cat "$out/resume.log"; exit 1; }
diff <(strip "$out/first.csv") <(strip "$out/one/report.csv") \
  || { echo "FAIL: the resumed unit gave different figures"; exit 1; }
echo "PASS: same figures on 1 and 2 threads; re-run ran 0 units; resume ran only the missing one"
