#!/usr/bin/env bash
# Stored units from other code are recomputed, never reused: a small extraction-only study is
# stored, then its unit file is made to look like (a) a result of a build with another code
# fingerprint and (b) a file of 0.1.x (format v1, key without a fingerprint). Each re-run must
# say why, run the unit again, give the same figures and leave the current fingerprint stored.
# Usage: check_stale_units.sh COMPARE_EXTRACTORS OUT_DIR
set -euo pipefail
exe=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
args=(--dataset sim-F1-short --extractors kstrong --max-frames 3 --no-odometry --quiet --threads 1
      --out "$out/s")
fail() { echo "FAIL: $*"; exit 1; }
run() { "$exe" "${args[@]}" > "$out/$1.log" 2>&1 || { cat "$out/$1.log"; fail "run $1 failed"; }; }
expect() { grep -q -- "$2" "$out/$1.log" || { cat "$out/$1.log"; fail "$1: expected '$2'"; }; }
strip() { cut -d, -f1-6,10-11 "$1"; }  # every column but the measured runtimes

run first
expect first "study: 1 unit(s), 0 stored, 1 to run"
fingerprint=$(sed -n 's/.*under code fingerprint \([0-9a-f]\{16\}\)$/\1/p' "$out/first.log")
[ -n "$fingerprint" ] || fail "no code fingerprint printed"
cp "$out/s/report.csv" "$out/first.csv"
unit=$(ls "$out"/s/units/sim-F1-short-test-0_kstrong_*.unit)
grep -q "^key .*|code=$fingerprint\$" "$unit" || fail "the stored key does not end in code=$fingerprint"
run same
expect same "study: 1 unit(s), 1 stored, 0 to run"

# (a) the same unit computed by other code
sed -i "s/|code=$fingerprint\$/|code=0123456789abcdef/" "$unit"
run other_code
expect other_code "1 stored unit(s) computed by other code are run again"
expect other_code "code=0123456789abcdef, this build code=$fingerprint"
expect other_code "study: 1 unit(s), 0 stored, 1 to run"
grep -q "^key .*|code=$fingerprint\$" "$unit" || fail "the recomputed unit was not stored"
diff <(strip "$out/first.csv") <(strip "$out/s/report.csv") || fail "the recomputed unit differs"

# (b) a file as 0.1.x wrote it: format v1 and the key without the fingerprint
sed -i -e '1s/.*/radar_extract unit result v1/' -e "s/|code=$fingerprint\$//" "$unit"
run old_format
expect old_format "format 'radar_extract unit result v1'"
expect old_format "study: 1 unit(s), 0 stored, 1 to run"
head -1 "$unit" | grep -q "unit result v2" || fail "the old-format file was not replaced"
diff <(strip "$out/first.csv") <(strip "$out/s/report.csv") || fail "the recomputed unit differs"
echo "PASS: other code's unit and a 0.1.x unit were recomputed ($fingerprint stored), same figures"
