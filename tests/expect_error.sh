#!/usr/bin/env bash
# Runs a driver that must refuse its input: usage expect_error.sh OUTDIR REGEX -- COMMAND ARGS...
# Passes when the command exits non-zero, prints exactly one line to stderr, that line matches REGEX, and OUTDIR
# holds no output afterwards (missing or empty).
set -u
out=$1 regex=$2
shift 3
rm -rf "$out"
err=$("$@" 2>&1 >/dev/null)
status=$?
fail() { echo "FAIL: $*"; echo "  command: $*"; echo "  stderr: $err"; exit 1; }
[ "$status" -ne 0 ] || fail "exit status 0"
[ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "stderr is not one line"
printf '%s\n' "$err" | grep -Eq -- "$regex" || fail "stderr does not match /$regex/"
if [ -d "$out" ] && [ -n "$(ls -A "$out")" ]; then fail "output left behind in $out: $(ls -A "$out")"; fi
echo "ok: status $status: $err"
