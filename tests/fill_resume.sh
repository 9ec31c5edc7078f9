#!/usr/bin/env bash
# A fill killed (SIGKILL) after a checkpoint and continued with --resume ends bit-identical to an uninterrupted one:
# the same particle states and contacts in fill.restart, the same fill.ene. Usage: fill_resume.sh FILL_PROGRAM
# (works in a temporary folder of its own, removed when the test passes)
set -u
. "$(dirname "$0")/work_folder.sh"
fill=$1
make_work_folder fill-resume
args="--N 3000 --t-max 0.03 --checkpoint-every 0.004 --seed 7"
"$fill" $args --out "$work/A" > "$work/A.log" 2>&1   # not settled after 30 ms: exits 3, final state written
[ -f "$work/A/fill.restart" ] || { echo "FAIL: uninterrupted run wrote no fill.restart"; cat "$work/A.log"; exit 1; }
"$fill" $args --out "$work/B" > "$work/B.log" 2>&1 &
pid=$!
# wait for the second checkpoint (t >= 8 ms), then kill without warning
for i in $(seq 1 600); do
  if [ -f "$work/B/fill.restart" ] && awk '/^timeStep/ {exit !($4 >= 0.008)}' "$work/B/fill.restart" 2>/dev/null; then break; fi
  sleep 0.05
done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
killedAt=$(awk '/^timeStep/ {print $4}' "$work/B/fill.restart")
[ -f "$work/B/fill.ene.part" ] || { echo "FAIL: no partial fill.ene.part after the kill"; exit 1; }
[ ! -f "$work/B/fill.ene" ] || { echo "FAIL: a complete-looking fill.ene exists after the kill"; exit 1; }
"$fill" $args --out "$work/B" --resume > "$work/B2.log" 2>&1
section() { grep -E '^(BaseParticle|LinearViscoelasticSlidingFrictionInteraction|MovableWall|InfiniteWall|timeStep)' "$1" | sort; }
if ! diff <(section "$work/A/fill.restart") <(section "$work/B/fill.restart") > "$work/diff.txt"; then
  echo "FAIL: resumed state differs from the uninterrupted one ($(wc -l < "$work/diff.txt") lines)"; exit 1
fi
cmp -s "$work/A/fill.ene" "$work/B/fill.ene" || { echo "FAIL: fill.ene differs after resume"; exit 1; }
echo "ok: killed at t = $killedAt s, resumed; final state and fill.ene identical to the uninterrupted run"
