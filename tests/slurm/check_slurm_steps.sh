#!/usr/bin/env bash
# The Slurm path of compare_extractors without a cluster: --slurm writes the units and the
# sbatch array script; the generated script itself is run once per array index (as Slurm
# would, with SLURM_ARRAY_TASK_ID set); --status reports done / failed (a task killed in the
# middle, an unreadable result) / missing; --merge refuses while units are missing and then
# writes the report of a local run of the same study (the same figures; byte-identical with
# the same stored units). With --tune the three stages (coarse, fine, testing) are prepared
# one after the other and give the local tuning's choice. The real cluster: check_slurm_cluster.sh.
# Usage: check_slurm_steps.sh COMPARE_EXTRACTORS OUT_DIR
set -euo pipefail
exe=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
cd "$out"
fail() { echo "FAIL: $*"; exit 1; }
strip() { cut -d, -f1-6,10-11 "$1"; }  # drop runtime_ms_mean/median/p95 (measurements)
args=(--dataset sim-F2-short,sim-F1-short --extractors kstrong,ca --max-frames 70 --quiet)

"$exe" "${args[@]}" --slurm "$out/s" --units-per-task 2 --partition debug --cpus-per-task 1 \
  > prepare.log 2>&1 || { cat prepare.log; fail "--slurm"; }
cat prepare.log
script=$out/s/slurm/stage1.sbatch
grep -qx "#SBATCH --array=0-1" "$script" || fail "expected --array=0-1 (4 units, 2 per task)"
grep -qx "#SBATCH --partition=debug" "$script" || fail "no --partition line"
grep -qx "#SBATCH --cpus-per-task=1" "$script" || fail "no --cpus-per-task line"
grep -Eq "^#SBATCH --time=[0-9]{2}:[0-9]{2}:00$" "$script" || fail "no measured --time"
grep -Eq "^#SBATCH --mem=[0-9]+M$" "$script" || fail "no measured --mem"
grep -q "^  sbatch '$script'$" prepare.log || fail "the sbatch command is not printed"
[ "$(grep -vc '^#' "$out/s/slurm/stage1.units")" -eq 4 ] || fail "the unit list is not 4 units"

# task 0 runs; task 1 is killed once it has started; then status and a refused merge
SLURM_ARRAY_TASK_ID=0 bash "$script" > task0.log 2>&1 || { cat task0.log; fail "task 0"; }
SLURM_ARRAY_TASK_ID=1 bash "$script" > task1.log 2>&1 &
pid=$!
for _ in $(seq 200); do [ -f "$out/s/slurm/attempts/stage1_task1" ] && break; sleep 0.05; done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
[ "$(ls "$out"/s/units/*.unit | wc -l)" -lt 4 ] || fail "task 1 finished before it was killed"
"$exe" --status "$out/s" > status1.log 2>&1 && fail "--status said complete"
cat status1.log
grep -q "failed: .*task 1 ended without finishing" status1.log || fail "the killed task is not reported"
grep -q "sbatch --array=1 " status1.log || fail "the resubmission is not task 1 alone"
"$exe" --merge "$out/s" > merge1.log 2>&1 && fail "--merge wrote a report with units missing"

# the same script again, every index: only task 1 runs units
ls -l --time-style=+%s.%N "$out"/s/units/*.unit | awk '{print $6, $7}' | sort > before.txt
for t in 0 1; do SLURM_ARRAY_TASK_ID=$t bash "$script" > "rerun$t.log" 2>&1; done
grep -q "2 unit(s), 2 stored, 0 to run" rerun0.log || fail "task 0 re-ran units"
grep -Eq "2 unit\(s\), [01] stored, [12] to run" rerun1.log || fail "task 1 did not redo its units"
ls -l --time-style=+%s.%N "$out"/s/units/*.unit | awk '{print $6, $7}' | sort > after.txt
[ "$(comm -23 before.txt after.txt | wc -l)" -eq 0 ] || fail "a stored unit was rewritten"
"$exe" --status "$out/s" > status2.log 2>&1 || { cat status2.log; fail "--status after the re-run"; }
grep -q "4 done, 0 running, 0 failed, 0 missing" status2.log || fail "not 6 done"

# an unreadable result: reported, and its task redoes it
unit=$(ls "$out"/s/units/sim-F1-short-test-0_ca_*.unit)
head -c 200 "$unit" > "$unit.cut" && mv "$unit.cut" "$unit"
"$exe" --status "$out/s" > status3.log 2>&1 && fail "--status ignored the unreadable result"
grep -q "unreadable result" status3.log || { cat status3.log; fail "the unreadable result is not reported"; }
task=$(awk -v f="$(basename "$unit")" '$2 == f {print $1}' "$out/s/slurm/stage1.units")
SLURM_ARRAY_TASK_ID=$task bash "$script" > redo.log 2>&1 || { cat redo.log; fail "redo task"; }
grep -q "1 stored, 1 to run" redo.log || fail "the task did not redo exactly the unreadable unit"

"$exe" --merge "$out/s" > merge.log 2>&1 || { cat merge.log; fail "--merge"; }
"$exe" "${args[@]}" --out "$out/local" > local.log 2>&1 || { cat local.log; fail "local run"; }
diff <(strip "$out/local/report.csv") <(strip "$out/s/report.csv") || fail "Slurm and local figures differ"
[ "$(wc -l < "$out/s/report.csv")" -eq 9 ] || fail "report.csv is not 8 rows and a header"
mkdir -p same && cp -r "$out/s/units" same/units
"$exe" "${args[@]}" --out "$out/same" > same.log 2>&1
cmp "$out/same/report.csv" "$out/s/report.csv" || fail "merge and a local run of the same units differ"
for f in report.md report.json report.html sim-F2-short_figure1.png sim-F1-short-test-0_paths.svg; do
  [ -s "$out/s/$f" ] || fail "--merge did not write $f"
done

# tuning: three prepared stages (coarse, fine, testing), each run as its array
cat > ranges.json <<'JSON'
{"F2": {"kstrong": {"k": {"coarse": [1, 3, 6], "fine": 3, "integer": true}}}}
JSON
targs=(--dataset sim-F2-short --extractors kstrong --tune --ranges ranges.json --max-frames 70 --quiet)
for stage in 1 2 3; do
  "$exe" "${targs[@]}" --slurm "$out/t" --units-per-task 8 > "tprep$stage.log" 2>&1 \
    || { cat "tprep$stage.log"; fail "--slurm --tune stage $stage"; }
  grep -q "^slurm: stage $stage " "tprep$stage.log" || { cat "tprep$stage.log"; fail "stage $stage not prepared"; }
  n=$(grep -vc '^#' "$out/t/slurm/stage$stage.units")
  for ((t = 0; t < n; ++t)); do
    SLURM_ARRAY_TASK_ID=$t bash "$out/t/slurm/stage$stage.sbatch" > "t$stage.$t.log" 2>&1 \
      || { cat "t$stage.$t.log"; fail "tuning stage $stage task $t"; }
  done
done
"$exe" "${targs[@]}" --slurm "$out/t" > tprep4.log 2>&1
grep -q "every unit of the study is stored" tprep4.log || fail "a fourth stage was prepared"
"$exe" --merge "$out/t" > tmerge.log 2>&1 || { cat tmerge.log; fail "--merge of the tuning"; }
"$exe" "${targs[@]}" --out "$out/tlocal" > tlocal.log 2>&1 || { cat tlocal.log; fail "local tuning"; }
diff <(grep '^tuned ' tlocal.log) <(grep '^tuned ' tmerge.log) || fail "the tuned parameters differ"
diff <(strip "$out/tlocal/report.csv") <(strip "$out/t/report.csv") || fail "tuned figures differ"
cmp "$out/tlocal/tuning_F2_kstrong_fine.csv" "$out/t/tuning_F2_kstrong_fine.csv" || fail "fine grids differ"
echo "PASS: --slurm script and unit list, killed task and unreadable result reported and redone" \
  "alone, --merge equals the local report; tuning in 3 prepared stages equals the local tuning"
