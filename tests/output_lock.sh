#!/usr/bin/env bash
# One run per output folder: while a fill runs in folder F, an impact started on F refuses at once (exit 2, one line
# naming the folder) and writes nothing into it; the fill's files are left alone. Then the fill is stopped.
# Usage: output_lock.sh FILL_PROGRAM IMPACT_PROGRAM TINY_BED   (works in a temporary folder of its own, removed when
# the test passes)
set -u
. "$(dirname "$0")/work_folder.sh"
fill=$1 impact=$2 bed=$3
make_work_folder output-lock
"$fill" --out "$work/busy" --threads 1 > "$work/fill.log" 2>&1 &
pid=$!
trap 'rc=$?; kill $pid 2> /dev/null; wait $pid 2> /dev/null; (exit $rc); end_work_folder' EXIT
for _ in $(seq 1 100); do [ -d "$work/busy" ] && break; sleep 0.1; done
sleep 0.5 # the folder exists once the lock is taken (makeOutputDirectory)
kill -0 $pid 2> /dev/null || { echo "FAIL: the fill ended before the test"; cat "$work/fill.log"; exit 1; }
before=$(ls -A "$work/busy" | sort)
err=$("$impact" --from "$bed" --out "$work/busy" --threads 1 2>&1 > /dev/null)
rc=$?
status=0
[ $rc = 2 ] || { echo "FAIL: the second run exited $rc, expected 2"; status=1; }
[ "$(printf '%s\n' "$err" | wc -l)" = 1 ] || { echo "FAIL: not one line on stderr: $err"; status=1; }
printf '%s\n' "$err" | grep -q "output directory '$work/busy' is in use by another run" ||
  { echo "FAIL: the error does not name the folder in use: $err"; status=1; }
ls -A "$work/busy" | grep -q "^impact" && { echo "FAIL: the refused run wrote into the folder"; status=1; }
kill -0 $pid 2> /dev/null || { echo "FAIL: the first run stopped (it should run on undisturbed)"; status=1; }
[ $status = 0 ] && echo "ok: $err (the fill's files before: ${before:-none})"
exit $status
