#!/usr/bin/env bash
# The sweep's Slurm scripts on a real Slurm: a one-node cluster on localhost (Debian's slurm-wlm and munge,
# installed when missing) in a temporary folder of its own, no accounting; the cluster runs the reduced sweep of
# tests/sweep_reduced.sh through drivers/sweep.py --slurm and the submit script, and its results.csv must equal the
# same sweep run here (every column but the wall-clock and threads: the programs give the same bits on any threads).
# Checked on the way: every job ends COMPLETED; each stage's logs are in OUT/logs as %x-%A_%a.out (a space in OUT);
# no log lands elsewhere; --mem, --time-limit and the preamble's lines are accepted by Slurm. Then a second sweep with
# stand-in programs whose release of 0.5 kg fails: that release's impact is cancelled (its dependency can never be
# met), the other release's impact still runs, and results.csv has its row only.
# The daemons avoid cgroups (proctrack/linuxproc, task/none, jobacct_gather/none): a container may not delegate them.
# The daemons are stopped and the folder removed at the end, passed or failed (a failure prints the logs first).
# Needs root (skipped otherwise). Usage: slurm_sweep.sh BUILD_DIR
set -u
build=$(cd "${1:?usage: slurm_sweep.sh BUILD_DIR}" && pwd)
here=$(cd "$(dirname "$0")/.." && pwd)
[ "$(id -u)" = 0 ] || { echo "SKIP: needs root (installs Slurm, starts its daemons)"; exit 77; }
for p in fill release impact; do
  [ -x "$build/$p" ] || { echo "FAIL: no $build/$p (build first)"; exit 1; }
done

if ! command -v sbatch >/dev/null || ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
   ! command -v munged >/dev/null; then
  echo "installing Debian's slurm-wlm and munge"
  export DEBIAN_FRONTEND=noninteractive
  { apt-get install -y slurm-wlm munge || { apt-get update && apt-get install -y slurm-wlm munge; }; } \
    > /dev/null 2>&1 ||
    { echo "FAIL: apt-get install -y slurm-wlm munge failed"; exit 1; }
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/dpm-slurm-sweep-XXXXXX") || { echo "FAIL: cannot make a temporary folder"; exit 1; }
chmod 755 "$work"  # munged wants its socket's folder open to all
d=$work/daemons
mkdir -p "$d/state" "$d/spool" "$d/munge-socket" "$d/munge"
chmod 700 "$d/munge"
chmod 755 "$d/munge-socket"
export SLURM_CONF=$d/slurm.conf  # every Slurm command and daemon below, and the jobs (sbatch exports it)

status=0
stop() {
  local rc=$? pid f
  [ $status = 0 ] || rc=1
  if [ -f "$d/slurmctld.pid" ]; then  # the jobs first (their steps outlive slurmd), then the daemons, by their pids
    scancel --user=root > /dev/null 2>&1
    for _ in $(seq 30); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 1; done
  fi
  if [ $rc != 0 ]; then
    for f in "$d/slurmctld.log" "$d/slurmd.log" "$d/munge/munged.log" "$work"/*.log "$work/slurm sweep/logs/"*.out; do
      [ -f "$f" ] && { echo "--- $f (last lines)"; tail -n 15 "$f"; }
    done
  fi
  for f in slurmd slurmctld munge/munged; do
    pid=$(cat "$d/$f.pid" 2>/dev/null) || continue
    kill "$pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
  done
  rm -rf "$work"
  exit $rc
}
trap stop EXIT
trap 'exit 143' INT TERM
fail() { echo "FAIL: $*"; status=1; }

# the local sweep: the one tests/sweep_reduced.sh runs
args=(reduced --bin "$build" --after-peak 0.003 --release-tolerance 1e-7 --release-time-step-factor 0)
t0=$(date +%s)
nice -n 10 python3 "$here/drivers/sweep.py" "${args[@]}" --out "$work/local" --jobs 2 > "$work/local.log" 2>&1 ||
  { fail "the local sweep exited $?"; exit 1; }
t_local=$(( $(date +%s) - t0 ))

# the cluster: munge with a key of its own on a socket of its own, Slurm on two free ports
head -c 1024 /dev/urandom > "$d/munge/munge.key"
chmod 400 "$d/munge/munge.key"
munged --socket="$d/munge-socket/munge.socket" --key-file="$d/munge/munge.key" --log-file="$d/munge/munged.log" \
  --pid-file="$d/munge/munged.pid" --seed-file="$d/munge/munged.seed" || { fail "munged did not start"; exit 1; }
read -r port1 port2 < <(python3 -c 'import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')
# the node as slurmd sees it (CPUs, sockets, cores, threads, memory), named localhost
node=$(slurmd -C | head -1 | sed 's/^NodeName=[^ ]*/NodeName=localhost NodeAddr=127.0.0.1/')
case $node in NodeName=localhost*CPUs=*RealMemory=*) ;; *) fail "slurmd -C gave '$node'"; exit 1 ;; esac
cat > "$SLURM_CONF" <<EOF
ClusterName=dpmtest
SlurmctldHost=localhost
SlurmctldPort=$port1
SlurmdPort=$port2
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/munge-socket/munge.socket
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/slurmctld.log
SlurmdLogFile=$d/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
MinJobAge=3600
$node State=UNKNOWN
PartitionName=dpmtest Nodes=localhost Default=NO MaxTime=INFINITE State=UP
EOF
slurmctld || { fail "slurmctld did not start"; exit 1; }
slurmd -N localhost || { fail "slurmd did not start"; exit 1; }
for _ in $(seq 60); do [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && break; sleep 1; done
[ "$(sinfo -h -o %T)" = idle ] || { fail "the node is not idle: $(sinfo -h -o '%T %E')"; exit 1; }

# wait_jobs: until no job is left (at most $1 s)
wait_jobs() {
  local t=0
  while [ -n "$(squeue -h)" ]; do
    [ $t -ge "$1" ] && { fail "jobs still queued after $1 s: $(squeue -h -o '%i %j %T %r' | tr '\n' ';')"; return 1; }
    sleep 5; t=$((t + 5))
  done
}
# jobs_table: "id name array-task state reason" of every job the controller knows (finished ones for MinJobAge)
jobs_table() {
  scontrol show job -o | awk '{split("", v)
    for (i = 1; i <= NF; i++) {k = $i; sub(/=.*/, "", k); v[k] = substr($i, length(k) + 2)}
    print v["JobId"], v["JobName"], ("ArrayTaskId" in v ? v["ArrayTaskId"] : "-"), v["JobState"], v["Reason"]}'
}

# the same sweep through Slurm: the generated scripts, the generated submit script; a space in OUT; the jobs niced
out="$work/slurm sweep"
echo 'renice -n 10 -p $$ > /dev/null  # a shared machine' > "$work/pre amble.sh"
python3 "$here/drivers/sweep.py" "${args[@]}" --out "$out" --slurm "$work/submit.sh" --partition dpmtest --mem 1G \
  --time-limit 00:30:00,collect=5 --preamble "$work/pre amble.sh" > "$work/generate.log" 2>&1 ||
  { fail "sweep.py --slurm exited $?"; exit 1; }
t0=$(date +%s)
(cd "$work" && bash submit.sh) > "$work/submit.log" 2>&1 || { fail "submit.sh exited $?"; exit 1; }
wait_jobs 3000 || exit 1
t_slurm=$(( $(date +%s) - t0 ))
jobs_table > "$work/states.txt"
# 2 releases, 2 impacts, collect
[ "$(awk '$4 == "COMPLETED"' "$work/states.txt" | wc -l)" = 5 ] && [ "$(wc -l < "$work/states.txt")" = 5 ] ||
  fail "not 5 jobs COMPLETED: $(tr '\n' ';' < "$work/states.txt")"
# the logs: one per run, named %x-%A_%a.out in OUT/logs; none in the submit folder or anywhere else in the folder
logs=$(cd "$out/logs" && ls | sed -E 's/[0-9]+_([0-9]+)\.out$/ID_\1.out/; s/-[0-9]+\.out$/-ID.out/' | sort |
       tr '\n' ' ')
[ "$logs" = "dpm-collect-ID.out dpm-impact-ID_0.out dpm-impact-ID_1.out dpm-release-ID_0.out dpm-release-ID_1.out " ] ||
  fail "OUT/logs holds: $logs"
stray=$(find "$work" -name '*.out' ! -path "$out/logs/*" | head -3)
[ -z "$stray" ] || fail "logs outside OUT/logs: $stray"
ls "$here"/slurm-*.out > /dev/null 2>&1 && fail "Slurm logs in the repository"

# the results: the same rows, the same values but the wall-clock and threads
python3 - "$work/local/results.csv" "$out/results.csv" <<'PY' || fail "results.csv differs from the local sweep's"
import csv, sys
local, slurm = ([{k: v for k, v in r.items() if k not in ("wall_s", "threads")} for r in csv.DictReader(open(p))]
                for p in sys.argv[1:])
assert len(local) == 2 and all(r["status"] == "done" for r in local), local
for a, b in zip(local, slurm):
    diff = {k: (a[k], b.get(k)) for k in a if a[k] != b.get(k)}
    assert not diff, f"{a['run']}: {diff}"
assert len(local) == len(slurm), (len(local), len(slurm))
# each run took the one core Slurm gave it (--cpus-per-task 1 -> OMP_NUM_THREADS -> --threads)
assert [r["threads"] for r in csv.DictReader(open(sys.argv[2]))] == ["1", "1"], "threads"
print(f"same rows: {len(local)} impacts, {len(local[0])} columns compared, F_max {[r['F_max_N'] for r in local]}")
PY

# a failed release blocks only its own impact: stand-in programs, the release of 0.5 kg fails at once
fake=$work/fake-bin
mkdir -p "$fake"
cat > "$fake/release" <<'EOF'
#!/bin/sh
# stand-in release: fails for --wall-mass 0.5, else writes a settled release.json
while [ $# -gt 0 ]; do case $1 in --wall-mass) m=$2 ;; --out) o=$2 ;; esac; shift; done
[ "$m" = 0.5 ] && { echo "error: stand-in failure"; exit 1; }
mkdir -p "$o" && echo '{"at_rest": true, "dx_final_m": 0}' > "$o/release.json"
EOF
cat > "$fake/impact" <<'EOF'
#!/bin/sh
while [ $# -gt 0 ]; do case $1 in --out) o=$2 ;; esac; shift; done
mkdir -p "$o" && echo '{"F_max_N": 1, "W_star_N": 1, "v_impact_mps": 1}' > "$o/summary.json"
EOF
chmod +x "$fake/release" "$fake/impact"
touch "$fake/fill" && chmod +x "$fake/fill"
python3 "$here/drivers/sweep.py" reduced --masses 0.5,2 --out "$work/failing" --bin "$fake" --slurm "$work/submit2.sh" \
  --partition dpmtest --mem 100M --time-limit 5 > "$work/generate2.log" 2>&1 ||
  fail "sweep.py --slurm (stand-in) exited $?"
last=$(awk '{print $1}' "$work/states.txt" | sort -n | tail -1)
(cd "$work" && bash submit2.sh) > "$work/submit2.log" 2>&1 || fail "submit2.sh exited $?"
wait_jobs 300
jobs_table | awk -v last="$last" '$1 > last {print $2, $3, $4, $5}' | sort > "$work/states2.txt"
# release 0 (0.5 kg) failed, its impact 0 cancelled as never satisfiable; release 1 and impact 1 ran; collect ran
want="dpm-collect - COMPLETED None
dpm-impact 0 CANCELLED DependencyNeverSatisfied
dpm-impact 1 COMPLETED None
dpm-release 0 FAILED NonZeroExitCode
dpm-release 1 COMPLETED None"
[ "$(cat "$work/states2.txt")" = "$want" ] || fail "a failed release's dependants: got
$(cat "$work/states2.txt")
wanted
$want"
[ "$(awk -F, 'NR > 1 {print $1 "/" $2}' "$work/failing/results.csv" 2>/dev/null)" = "reduced/M2-v10" ] ||
  fail "the stand-in sweep's results.csv has not the one row of the 2 kg wall"

[ $status = 0 ] && echo "ok: reduced sweep through Slurm in ${t_slurm} s (here: ${t_local} s), results.csv the same;" \
  "a failed release cancelled only its own impact"
exit $status
