#!/usr/bin/env bash
# release --resume: a release killed (SIGKILL) while the light wall slides, then continued with --resume, ends with the
# same particle and wall states bit for bit as an uninterrupted run, and writes the same wall log (the log lines after
# the last checkpoint are dropped and rewritten). Both runs stop at --t-max 0.03 s, before the wall comes to rest, so
# they must also exit with status 3 and the "not at rest" error. The runs use cadences other than the defaults
# (--check-every, --log-every, --checkpoint-every); the resume, given none of them, keeps the checkpoint's, so its
# release.ene is the uninterrupted run's too and its release.ini records what ran; a resume given another cadence is
# refused. With --time-step-factor the release runs at that step, and a resume at another step is refused.
# Usage: release_resume.sh SMALL_BED_FOLDER_FILE RELEASE_PROGRAM   (the file names the folder of the small_bed
# test's bed, small_bed.sh; the bed is copied into this test's temporary folder, removed when the test passes)
set -u
. "$(dirname "$0")/kill_after_checkpoint.sh"
. "$(dirname "$0")/work_folder.sh"
release=$2
filldir=$(cat "$1" 2>/dev/null) || { echo "FAIL: no settled bed: $1 missing (run the small_bed test first)"; exit 1; }
[ -f "$filldir/fill.restart" ] || { echo "FAIL: no settled bed in $filldir (run the small_bed test first)"; exit 1; }
make_work_folder release-resume
cp -r "$filldir" "$work/fill"
filldir=$work/fill
# M_w = 0.1 kg: the 2000-grain bed pushes with 0.07 N against a friction threshold of 0.021 N, so the wall slides
# (cadences other than the defaults: the resumed run, given none of them, must take them from its checkpoint)
args="--from $filldir/fill.restart --wall-mass 0.1 --t-max 0.03 --checkpoint-every 0.01 --check-every 100 --log-every 50"
"$release" $args --out "$work/full" > "$work/full.log" 2>&1
rc=$?
status=0
[ $rc = 3 ] || { echo "FAIL: the uninterrupted release exited $rc, expected 3 (not at rest within --t-max)"; tail -3 "$work/full.log"; exit 1; }
grep -q "not at rest within --t-max 0.03 s" "$work/full.log" || { echo "FAIL: no 'not at rest' error"; status=1; }
t0=$(awk '/^timeStep/ {print $4}' "$filldir/fill.restart")
killedAt=$(kill_after_checkpoint "$work/killed/release.restart" "$(awk -v t="$t0" 'BEGIN{print t + 0.02}')" "$work/killed.log" \
  "$release" $args --out "$work/killed")
[ -f "$work/killed/release.json" ] && { echo "FAIL: the killed release wrote release.json"; status=1; }
"$release" --out "$work/killed" --resume --check-every 200 > "$work/conflict.log" 2>&1
rc=$?
{ [ $rc = 2 ] && grep -q "check-every 200 differs from the interrupted run's 100" "$work/conflict.log"; } ||
  { echo "FAIL: a resume with another --check-every exited $rc"; tail -2 "$work/conflict.log"; status=1; }
"$release" --out "$work/killed" --resume > "$work/resumed.log" 2>&1
rc=$?
[ $rc = 3 ] || { echo "FAIL: the resumed release exited $rc, expected 3"; tail -3 "$work/resumed.log"; exit 1; }
state() { grep -E '^(BaseParticle|MovableWall|InfiniteWall|timeStep)' "$1" | sort; }
if ! diff -q <(state "$work/full/release.restart") <(state "$work/killed/release.restart") > /dev/null; then
  echo "FAIL: killed at t = $killedAt s and resumed, the final state differs from the uninterrupted run"; status=1
fi
for f in release-wall.log release.ene; do
  cmp -s "$work/full/$f" "$work/killed/$f" || { echo "FAIL: the resumed $f differs from the uninterrupted one"; status=1; }
done
# the records say what ran (the checkpoint's mass and cadences), not the defaults of the options not given again
for kv in "wall-mass = 0.1" "check-every = 100" "log-every = 50" "checkpoint-every = 0.01"; do
  grep -qx "$kv" "$work/killed/release.ini" || { echo "FAIL: the resumed release.ini lacks '$kv'"; status=1; }
done
dx=$(tail -1 "$work/full/release-wall.log" | awk '{print $2}')
awk -v d="$dx" 'BEGIN{exit !(d > 0)}' || { echo "FAIL: the wall did not move ($dx m): the test would not exercise a sliding wall"; status=1; }
# --time-step-factor: dt = 0.1 t_c = 5.5e-6 s (t_c = 55 us at the bed's k = 1.2e5 N/m) in place of the fill's t_c/50,
# and a resume with another factor is refused (it would not end as the uninterrupted run)
"$release" $args --time-step-factor 0.1 --out "$work/coarse" > "$work/coarse.log" 2>&1
dt=$(awk '/^timeStep/ {print $2}' "$work/coarse/release.restart")
awk -v d="$dt" 'BEGIN{exit !((d - 5.5e-6)^2 < (1e-12 * 5.5e-6)^2)}' ||
  { echo "FAIL: --time-step-factor 0.1 ran at dt = $dt s, not 5.5e-06 s"; status=1; }
"$release" --out "$work/coarse" --resume --time-step-factor 0.05 > "$work/coarse-resume.log" 2>&1
rc=$?
{ [ $rc = 2 ] && grep -q "the checkpoint of this release runs at 5.5e-06 s" "$work/coarse-resume.log"; } ||
  { echo "FAIL: a resume at another time step exited $rc"; tail -2 "$work/coarse-resume.log"; status=1; }
[ $status = 0 ] && echo "ok: killed at t = $killedAt s while the wall slid ($dx m by the end), resumed: same state and wall log"
exit $status
