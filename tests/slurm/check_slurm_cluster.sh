#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, started and stopped by this script:
# munged, slurmctld and slurmd (Debian slurm-wlm and munge, installed when missing) on
# 127.0.0.1 with non-default ports and a generated slurm.conf in a temporary folder (2 CPUs,
# proctrack/linuxproc, task/none). On it, a small study (3 extractors x 2 short sequences) runs
# as an array job; --merge must give the figures of a local run of the same study. Then one
# array task is killed on purpose (scancel while it runs), --status must name it (with its
# log) and --merge must refuse; the same array is submitted again and only that task's unit
# may run. Every wait is bounded; the script stops exactly the pids it started and removes
# every file it made.
# Usage: check_slurm_cluster.sh COMPARE_EXTRACTORS
# Exit 77 (ctest: skipped) when slurm-wlm/munge are missing and cannot be installed (not root).
set -euo pipefail
exe=$1
start_time=$(date +%s)
log() { echo "[cluster $(($(date +%s) - start_time)) s] $*"; }

# ---- Slurm and MUNGE: installed when missing (CI runs as root on a fresh Debian 12)
if ! command -v slurmctld > /dev/null || ! command -v slurmd > /dev/null ||
   ! command -v munged > /dev/null || ! command -v sbatch > /dev/null; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "SKIPPED: slurm-wlm and munge are not installed and this is not root"; exit 77
  fi
  log "installing slurm-wlm munge"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge > /dev/null
fi

tmp=$(mktemp -d /tmp/radar_extract_slurm.XXXXXX)
chmod 700 "$tmp"
pids=()
jobs_submitted=()
# Watchdog: the whole test stays under ctest's 300 s even if every bounded wait ran out.
sleep 270 &
watchdog=$!
( while kill -0 "$watchdog" 2> /dev/null; do sleep 1; done
  kill -0 $$ 2> /dev/null && [ ! -f "$tmp/done" ] && kill -TERM $$ ) 2> /dev/null &
watcher=$!
trap 'echo "FAIL: the test ran out of its 270 s"; exit 124' TERM INT
cleanup() {
  set +e
  export SLURM_CONF=$tmp/etc/slurm.conf
  for j in "${jobs_submitted[@]}"; do timeout 10 scancel "$j" 2> /dev/null; done
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2> /dev/null; done
  for pid in "${pids[@]}"; do  # bounded: 15 s each, then KILL
    for _ in $(seq 150); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2> /dev/null && { echo "pid $pid did not stop; killing it"; kill -KILL "$pid"; }
    wait "$pid" 2> /dev/null
  done
  touch "$tmp/done"
  kill "$watchdog" "$watcher" 2> /dev/null
  wait "$watchdog" "$watcher" 2> /dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for f in "$tmp"/log/*.log; do [ -f "$f" ] && { echo "--- $f (tail)"; tail -n 20 "$f"; }; done
  exit 1
}

# ---- two free non-default ports (not Slurm's 6817/6818)
free_port() {
  local p
  for _ in $(seq 100); do
    p=$((20000 + RANDOM % 20000))
    if ! (exec 3<> "/dev/tcp/127.0.0.1/$p") 2> /dev/null; then echo "$p"; return; fi
  done
  fail "no free port"
}
ctld_port=$(free_port)
slurmd_port=$(free_port)
[ "$ctld_port" != "$slurmd_port" ] || slurmd_port=$((ctld_port + 1))

mkdir -p "$tmp"/{etc,munge,state,spool,log,run,study}
chmod 700 "$tmp"/munge
host=$(hostname -s)
# ---- MUNGE: its own key, socket, pid, seed and log in the temporary folder
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
socket=$tmp/munge/munge.socket
munged -F -f --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  --log-file="$tmp/log/munged.log" > "$tmp/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || fail "munged did not create its socket within 10 s"
munge -S "$socket" -n | unmunge -S "$socket" > /dev/null || fail "munge/unmunge round trip"
log "munged up (pid ${pids[0]}, socket $socket)"

# ---- slurm.conf: one node (this host, 127.0.0.1), 2 CPUs, everything in the temp folder
cat > "$tmp/etc/slurm.conf" << CONF
ClusterName=radar-extract-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=2000 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/etc/slurm.conf
slurmctld -D -c -f "$SLURM_CONF" > "$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N "$host" -f "$SLURM_CONF" > "$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
state=
for _ in $(seq 120); do  # bounded: 60 s
  state=$(timeout 5 sinfo -h -n "$host" -o %T 2> /dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "the node is not idle within 60 s (state '$state')"
log "slurmctld (pid ${pids[1]}, port $ctld_port) and slurmd (pid ${pids[2]}, port $slurmd_port) up; node $host idle"
if command -v ss > /dev/null; then  # localhost only
  ss -ltnp 2> /dev/null | grep -E "\"slurm(ctld|d)\"" | awk '{print "listening:", $4, $6}'
  [ "$(ss -ltnp 2> /dev/null | grep -cE "\"slurm(ctld|d)\"")" -ge 2 ] \
    || fail "ss shows no listening socket of slurmctld and slurmd"
  ss -ltnp 2> /dev/null | grep -E "\"slurm(ctld|d)\"" | grep -Ev "127\.0\.0\.1:" \
    && fail "a Slurm daemon listens beyond 127.0.0.1"
fi

wait_for_job() {  # bounded: $2 seconds
  local job=$1 limit=$2
  for _ in $(seq $((limit * 2))); do
    [ -z "$(timeout 10 squeue -h -j "$job" -o %i 2> /dev/null)" ] && return 0
    sleep 0.5
  done
  timeout 10 squeue -j "$job"
  fail "job $job not finished within $limit s"
}
submit() {  # prints sbatch's own line; returns the job id in $job
  local line
  line=$(timeout 30 sbatch "$@") || fail "sbatch $*"
  echo "$line"
  job=${line##* }
  jobs_submitted+=("$job")
}

# ---- the study as an array job: 6 units, one per task, the last one killed while it runs
study=$tmp/study/s
args=(--dataset sim-F2-short,sim-F1-short --extractors kstrong,ca,bfar --max-frames 70 --quiet)
cd "$tmp/study"
"$exe" "${args[@]}" --slurm "$study" --units-per-task 1 --cpus-per-task 1 --time 10 --mem 500 \
  || fail "--slurm"
script=$study/slurm/stage1.sbatch
grep -qx "#SBATCH --array=0-5" "$script" || fail "not an array of 6 tasks"
submit "$script"
first=$job
for _ in $(seq 1200); do  # bounded: 120 s for task 5 to start
  [ -f "$study/slurm/attempts/stage1_task5" ] && break
  sleep 0.1
done
[ -f "$study/slurm/attempts/stage1_task5" ] || fail "task 5 did not start within 120 s"
timeout 10 scancel --signal=KILL "${first}_5" || fail "scancel ${first}_5"
log "killed array task ${first}_5 while it ran"
wait_for_job "$first" 120
unit5=$(awk '$1 == 5 {print $2}' "$study/slurm/stage1.units")
[ ! -f "$study/units/$unit5" ] || fail "task 5 finished before it was killed"
[ "$(ls "$study"/units/*.unit | wc -l)" -eq 5 ] || fail "expected 5 stored units"

"$exe" --status "$study" > "$tmp/status1.log" 2>&1 && fail "--status said complete"
cat "$tmp/status1.log"
grep -q "5 done, 0 running, 1 failed, 0 missing" "$tmp/status1.log" || fail "status counts"
grep -q "failed: .*task 5 (job ${first}_5) ended without finishing.*; log $study/slurm/logs/stage1_${first}_5.log" \
  "$tmp/status1.log" || fail "the killed task is not named with its log"
[ -f "$study/slurm/logs/stage1_${first}_5.log" ] || fail "the named log does not exist"
"$exe" --merge "$study" > "$tmp/merge1.log" 2>&1 && fail "--merge with a unit missing"

# ---- the same array again: only task 5's unit runs
ls -li --time-style=+%s.%N "$study"/units/*.unit | awk '{print $1, $7, $8}' | sort > "$tmp/before"
submit "$script"
second=$job
wait_for_job "$second" 120
for t in 0 1 2 3 4; do
  grep -q "1 unit(s), 1 stored, 0 to run" "$study/slurm/logs/stage1_${second}_$t.log" \
    || fail "task $t of the resubmission ran a unit"
done
grep -q "1 unit(s), 0 stored, 1 to run" "$study/slurm/logs/stage1_${second}_5.log" \
  || fail "task 5 of the resubmission did not run its unit"
ls -li --time-style=+%s.%N "$study"/units/*.unit | awk '{print $1, $7, $8}' | sort > "$tmp/after"
[ -z "$(comm -23 "$tmp/before" "$tmp/after")" ] || fail "a stored unit was rewritten"
[ "$(ls "$study"/units/*.unit | wc -l)" -eq 6 ] || fail "not 6 units after the resubmission"
log "resubmission ran only ${unit5}"
"$exe" --status "$study" || fail "--status after the resubmission"

# ---- merge, and the same study run locally
"$exe" --merge "$study" > "$tmp/merge.log" 2>&1 || { cat "$tmp/merge.log"; fail "--merge"; }
"$exe" "${args[@]}" --out "$tmp/study/local" > "$tmp/local.log" 2>&1 || fail "local run"
strip() { cut -d, -f1-6,10-11 "$1"; }  # all but the measured runtime columns
diff <(strip "$tmp/study/local/report.csv") <(strip "$study/report.csv") \
  || fail "the Slurm and the local report.csv differ"
[ "$(wc -l < "$study/report.csv")" -eq 13 ] || fail "report.csv is not 12 rows and a header"
grep -q "^sim-F2-short,kstrong,paper-F2,sim-F2-short-test-0,[0-9.]*,[0-9.]*," "$study/report.csv" \
  || fail "no t_err/r_err figures in report.csv"
mkdir -p "$tmp/study/same" && cp -r "$study/units" "$tmp/study/same/units"
"$exe" "${args[@]}" --out "$tmp/study/same" > /dev/null 2>&1 || fail "local run on the same units"
cmp "$tmp/study/same/report.csv" "$study/report.csv" || fail "merge and local report differ"
cd /
log "PASS: 6 units as Slurm array job $first (task 5 killed), resubmitted as $second (only task 5 ran);" \
  "report.csv equals the local run's figures; byte-identical with the same units"
echo "PASS: cluster study equals the local study; the killed task alone re-ran"
