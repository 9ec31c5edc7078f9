#!/usr/bin/env bash
# The small settled bed that the prepare_protocol and release_resume tests share (a ctest fixture): 2000 grains about
# 1.7 cm deep, `fill --N 2000 --seed 3 --restitution 0.5 --settle-tolerance 1e-6`, which must settle to that tolerance
# (fill exits 0), made in a fresh temporary folder whose path it writes to FOLDER_FILE. With --remove (the fixture's
# cleanup, after both tests), removes that folder and FOLDER_FILE; the tests work on copies of the bed, which a failed
# test keeps.
# Usage: small_bed.sh FILL_PROGRAM FOLDER_FILE | small_bed.sh --remove FOLDER_FILE
set -u
if [ "$1" = --remove ]; then
  [ -f "$2" ] || exit 0
  rm -rf "$(cat "$2")"
  rm -f "$2"
  exit 0
fi
fill=$1 record=$2
rm -f "$record"
dir=$(mktemp -d "${TMPDIR:-/tmp}/dpm-small-bed-XXXXXX") || { echo "FAIL: cannot make a temporary folder"; exit 1; }
"$fill" --N 2000 --seed 3 --restitution 0.5 --settle-tolerance 1e-6 --out "$dir"
rc=$?
[ $rc = 0 ] || { echo "FAIL: fill exited $rc; kept its files in $dir"; exit 1; }
echo "$dir" > "$record"
echo "ok: a settled bed in $dir (until the small_bed fixture's cleanup)"
