#!/usr/bin/env bash
# Runs a driver that must refuse its input: usage expect_error.sh NAME REGEX -- COMMAND ARGS...
# The command runs in a fresh temporary folder, whose path replaces @TMP@ in its arguments (e.g. --out @TMP@/NAME).
# Passes when the command exits non-zero, prints exactly one line to stderr, that line matches REGEX, and the folder
# holds no output afterwards: at most the folder NAME (the driver's --out), and that empty.
set -u
. "$(dirname "$0")/work_folder.sh"
name=$1 regex=$2
shift 3
make_work_folder "cli-$name"
args=()
for a in "$@"; do args+=("${a//@TMP@/$work}"); done
err=$(cd "$work" && "${args[@]}" 2>&1 >/dev/null)
status=$?
fail() { echo "FAIL: $*"; echo "  command: ${args[*]}"; echo "  stderr: $err"; exit 1; }
[ "$status" -ne 0 ] || fail "exit status 0"
[ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "stderr is not one line"
printf '%s\n' "$err" | grep -Eq -- "$regex" || fail "stderr does not match /$regex/"
left=$(cd "$work" && ls -A | grep -vxF -- "$name"; [ -d "$name" ] && ls -A "$name" | sed "s|^|$name/|")
[ -z "$left" ] || fail "output left behind in $work: $left"
echo "ok: status $status: $err"
