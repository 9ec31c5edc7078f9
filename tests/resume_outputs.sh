#!/usr/bin/env bash
# A run killed twice (SIGKILL, at steps drawn at random after a checkpoint) and continued each time with --resume and
# no other option writes every output file of an uninterrupted run byte for byte: the checkpoint's counters, the
# energy and wall logs, the .ini and the .json (but for its two clock figures, wall_s and particle_steps_per_s, which
# time the process). The runs use cadences other than the defaults, which the resumes must take from the interrupted
# run. After each kill, the folder holds only the checkpoint and files named .part: nothing unfinished looks final.
# Usage: resume_outputs.sh NAME PROGRAM SEED BED -- ARGS...
#   NAME names the checkpoint (<out>/NAME.restart); SEED seeds the kill times; BED is a file naming the folder of a
#   settled bed (the small_bed test's), copied into this test's temporary folder as @BED@ in ARGS, or - for none.
set -u
. "$(dirname "$0")/work_folder.sh"
name=$1 program=$2 seed=$3 bed=$4
shift 5
make_work_folder "resume-$name"
if [ "$bed" != - ]; then
  beddir=$(cat "$bed" 2>/dev/null) || { echo "FAIL: no settled bed: $bed missing (run the small_bed test first)"; exit 1; }
  cp -r "$beddir" "$work/bed" || exit 1
fi
args=("${@//@BED@/$work/bed}")
restartTime() { awk '/^timeStep/ {print $4}' "$1"; }

# the uninterrupted run, in U/run (the same --out text in both runs: the records name it)
mkdir "$work/U" "$work/K"
(cd "$work/U" && "$program" "${args[@]}" --out run > ../U.log 2>&1)
rcU=$?
{ [ $rcU = 0 ] || [ $rcU = 3 ]; } || { echo "FAIL: the uninterrupted run exited $rcU"; tail -3 "$work/U.log"; exit 1; }
t0=0
if [ "$bed" != - ]; then t0=$(restartTime "$work/bed/fill.restart"); fi
tEnd=$(restartTime "$work/U/run/$name.restart")

# killAfter T LOG CMD...: runs CMD in K/, kills it once its checkpoint records a time >= T; fails if it ended first
killAfter() {
  local t=$1 log=$2 i; shift 2
  (cd "$work/K" && exec "$@" > "../$log" 2>&1) &
  local pid=$!
  for i in $(seq 1 6000); do
    awk -v t="$t" '/^timeStep/ {exit !($4 >= t)}' "$work/K/run/$name.restart" 2>/dev/null && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.02
  done
  kill -9 $pid 2>/dev/null || { echo "FAIL: the run ended before its checkpoint reached t = $t s"; exit 1; }
  wait $pid 2>/dev/null
  local f
  for f in "$work"/K/run/*; do
    case $f in */$name.restart | *.part) ;; *) echo "FAIL: a killed run left ${f##*/}, which looks final"; exit 1 ;; esac
  done
}
# two kill times, in the first and the second half of the run (drawn from SEED)
RANDOM=$seed
tA=$(awk -v a="$t0" -v b="$tEnd" -v u=$((RANDOM % 1000)) 'BEGIN{printf "%.9g", a + (b - a) * (0.1 + 0.4 * u / 1000)}')
tB=$(awk -v a="$t0" -v b="$tEnd" -v u=$((RANDOM % 1000)) 'BEGIN{printf "%.9g", a + (b - a) * (0.55 + 0.35 * u / 1000)}')
killAfter "$tA" K1.log "$program" "${args[@]}" --out run
killedA=$(restartTime "$work/K/run/$name.restart")
killAfter "$tB" K2.log "$program" --out run --resume
killedB=$(restartTime "$work/K/run/$name.restart")
(cd "$work/K" && "$program" --out run --resume > ../K3.log 2>&1)
rcK=$?
[ $rcK = $rcU ] || { echo "FAIL: the resumed run exited $rcK, the uninterrupted one $rcU"; tail -3 "$work/K3.log"; exit 1; }

status=0
clockless() { grep -vE '^  "(wall_s|particle_steps_per_s)": ' "$1"; }
files=$(cd "$work/U/run" && ls)
[ "$files" = "$(cd "$work/K/run" && ls)" ] ||
  { echo "FAIL: the runs wrote other files: $(echo $files) against $(cd "$work/K/run" && echo *)"; status=1; }
for f in $files; do
  case $f in
    *.json) cmp -s <(clockless "$work/U/run/$f") <(clockless "$work/K/run/$f") ;;
    *) cmp -s "$work/U/run/$f" "$work/K/run/$f" ;;
  esac || { echo "FAIL: $f differs from the uninterrupted run's"; status=1; }
done
[ $status = 0 ] && echo "ok: killed at t = $killedA s and $killedB s (seed $seed), resumed twice: $(echo $files) as the uninterrupted run's"
exit $status
