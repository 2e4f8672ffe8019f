#!/usr/bin/env bash
# --param icp.KEY=VALUE reaches every unit's odometry and its stored key: a tiny study (one
# unit, 3 scans) with the defaults, the same with a default given explicitly (same key: reused),
# with a changed setting (new key naming it: run, another trajectory, the report names it),
# resumed with that setting (reused) and with the defaults again (the first unit, reused).
# Bad keys, values and combinations are refused naming what is wrong.
# Usage: check_odometry_settings.sh COMPARE_EXTRACTORS OUT_DIR
set -euo pipefail
exe=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
args=(--dataset sim-F1-short --extractors kstrong --max-frames 3 --quiet --threads 1
      --out "$out/s")
tum=sim-F1-short-test-0_kstrong.tum
fail() { echo "FAIL: $*"; exit 1; }
run() {
  local name=$1
  shift
  "$exe" "${args[@]}" "$@" > "$out/$name.log" 2>&1 || { cat "$out/$name.log"; fail "run $name failed"; }
}
expect() { grep -q -- "$2" "$out/$1.log" || { cat "$out/$1.log"; fail "$1: expected '$2'"; }; }
refused() {  # refused NAME TEXT ARGS...: exits non-zero and names TEXT
  local name=$1 text=$2
  shift 2
  if "$exe" "${args[@]}" "$@" > "$out/$name.log" 2>&1; then fail "$name: accepted"; fi
  expect "$name" "$text"
}
units() { ls "$out"/s/units/*.unit | wc -l; }

run defaults
expect defaults "study: 1 unit(s), 0 stored, 1 to run"
expect defaults "Odometry: CT-ICP with its default settings."
grep -q "^key .*;odometry=ct_icp-defaults|" "$out"/s/units/*.unit || fail "default key"
cp "$out/s/$tum" "$out/defaults.tum"

# a default value given explicitly is the same unit
run explicit_default --param icp.strain_retry_sigmas=0
expect explicit_default "study: 1 unit(s), 1 stored, 0 to run"

# a changed setting: a new unit whose key names it, computed with it
run changed --param icp.max_range_m=40
expect changed "study: 1 unit(s), 0 stored, 1 to run"
expect changed "settings changed from the defaults: icp.max_range_m=40"
[ "$(units)" = 2 ] || fail "expected the changed unit beside the default one"
grep -q "^key .*;odometry=ct_icp:max_range_m=40|" "$out"/s/units/*.unit || fail "changed key"
cmp -s "$out/defaults.tum" "$out/s/$tum" && fail "icp.max_range_m=40 did not change the trajectory"
grep -q "settings changed from the defaults: icp.max_range_m=40" "$out/s/report.md" ||
  fail "report.md does not name the setting"
grep -q "(odometry icp.max_range_m=40)" "$out/s/report.md" || fail "the table title does not name it"
grep -q '"max_range_m": "40"' "$out/s/report.json" || fail "report.json does not name the setting"
grep -q "icp.max_range_m=40" "$out/s/report.html" || fail "report.html does not name the setting"
cp "$out/s/$tum" "$out/changed.tum"

# resumed with the same settings (another spelling, another order): reused, same figures
run same_again --param icp.strain_retry_sigmas=0 --param icp.max_range_m=40.0
expect same_again "study: 1 unit(s), 1 stored, 0 to run"
cmp -s "$out/changed.tum" "$out/s/$tum" || fail "the reused unit gave another trajectory"
# and with the defaults: the first unit, still stored
run defaults_again
expect defaults_again "study: 1 unit(s), 1 stored, 0 to run"
cmp -s "$out/defaults.tum" "$out/s/$tum" || fail "the default unit gave another trajectory"

refused bad_key "icp.no_such_key: unknown; valid: " --param icp.no_such_key=1
refused bad_value "icp.strain_retry_sigmas: 'abc' is not a number" --param icp.strain_retry_sigmas=abc
refused out_of_range "icp.strain_retry_sigmas: '-1'" --param icp.strain_retry_sigmas=-1
refused joint_bound "icp.\*: ct_icp::settings.min_range_m/max_range_m" --param icp.max_range_m=1
refused no_odometry "odometry settings need the odometry" --no-odometry --param icp.max_range_m=40
echo "PASS: icp settings reach the odometry and the unit key; defaults and repeats reuse units"
