#!/usr/bin/env bash
# release --resume refuses what would not end as the uninterrupted run: a resume given another cadence (--check-every)
# or another --time-step-factor than its checkpoint's stops with one line. On the small bed, M_w = 0.1 kg slides and
# is not at rest by --t-max 0.03 s, so the release exits 3 with the "not at rest" error; --time-step-factor 0.1 runs at
# 0.1 t_c. (That a killed and resumed release writes the uninterrupted run's files byte for byte is resume_outputs.sh.)
# Usage: release_resume.sh SMALL_BED_FOLDER_FILE RELEASE_PROGRAM   (the file names the folder of the small_bed
# test's bed, small_bed.sh; the bed is copied into this test's temporary folder, removed when the test passes)
set -u
. "$(dirname "$0")/work_folder.sh"
release=$2
filldir=$(cat "$1" 2>/dev/null) || { echo "FAIL: no settled bed: $1 missing (run the small_bed test first)"; exit 1; }
[ -f "$filldir/fill.restart" ] || { echo "FAIL: no settled bed in $filldir (run the small_bed test first)"; exit 1; }
make_work_folder release-resume
cp -r "$filldir" "$work/fill"
filldir=$work/fill
# M_w = 0.1 kg: the 2000-grain bed pushes with 0.07 N against a friction threshold of 0.021 N, so the wall slides
args="--from $filldir/fill.restart --wall-mass 0.1 --t-max 0.03 --checkpoint-every 0.01 --check-every 100 --log-every 50"
"$release" $args --out "$work/full" > "$work/full.log" 2>&1
rc=$?
status=0
[ $rc = 3 ] || { echo "FAIL: the uninterrupted release exited $rc, expected 3 (not at rest within --t-max)"; tail -3 "$work/full.log"; exit 1; }
grep -q "not at rest within --t-max 0.03 s" "$work/full.log" || { echo "FAIL: no 'not at rest' error"; status=1; }
# (a release that ended unsettled is continued from its checkpoint, with the options of its .ini)
"$release" --out "$work/full" --resume --check-every 200 > "$work/conflict.log" 2>&1
rc=$?
{ [ $rc = 2 ] && grep -q "check-every 200 differs from the interrupted run's 100" "$work/conflict.log"; } ||
  { echo "FAIL: a resume with another --check-every exited $rc"; tail -2 "$work/conflict.log"; status=1; }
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
{ [ $rc = 2 ] && grep -q "time-step-factor 0.05 differs from the interrupted run's 0.1" "$work/coarse-resume.log"; } ||
  { echo "FAIL: a resume at another time step exited $rc"; tail -2 "$work/coarse-resume.log"; status=1; }
[ $status = 0 ] && echo "ok: the wall slid $dx m; resumes with another cadence or time step refused"
exit $status
