#!/usr/bin/env bash
# Opt-in (ctest -L sanitize): the unit tests (every case) and a short impact on the tiny bed, on two threads, built
# with AddressSanitizer and UndefinedBehaviorSanitizer (float-cast-overflow included; -fno-sanitize-recover=all: the
# first finding stops the program) in a build folder of its own; passes only if no sanitizer reports anything.
# Usage: sanitize.sh SOURCE_DIR CXX   (builds and runs in a temporary folder of its own, removed when the test passes)
set -u
. "$(dirname "$0")/work_folder.sh"
src=$1 cxx=$2
make_work_folder sanitize
flags="-fsanitize=address,undefined -fsanitize=float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
# halt at the first finding, with its stack; no leak check of the programs' ends is skipped
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
start=$(date +%s)
cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" > "$work/configure.log" 2>&1 ||
  { echo "FAIL: configure"; tail -20 "$work/configure.log"; exit 1; }
nice -n 10 cmake --build "$work/build" -j2 --target unit_tests impact > "$work/build.log" 2>&1 ||
  { echo "FAIL: build"; grep -m 20 -E "error|Error" "$work/build.log"; exit 1; }
echo "built in $(( $(date +%s) - start )) s"
ldd "$work/build/tests/unit_tests" | grep -q libasan || { echo "FAIL: unit_tests is not built with AddressSanitizer"; exit 1; }
status=0
# a run passes if it exits 0 and its output holds no sanitizer report (a report of a child process, or one that a
# program survived, would otherwise go unnoticed)
check() {
  local name=$1 rc=$2 log=$3
  if [ "$rc" != 0 ] || grep -qE "runtime error|ERROR: (Address|Leak|UndefinedBehavior)Sanitizer|SUMMARY: " "$log"; then
    echo "FAIL: $name exited $rc"
    grep -m 1 -A 30 -E "runtime error|ERROR: (Address|Leak|UndefinedBehavior)Sanitizer" "$log" || tail -20 "$log"
    status=1
  else
    echo "ok: $name ($(( $(date +%s) - start )) s so far): $(tail -n 1 "$log")"
  fi
}
mkdir "$work/tmp"
export TMPDIR=$work/tmp # the tests' own temporary folders (a failed test's is kept) inside this one
(cd "$work" && "$work/build/tests/unit_tests") > "$work/unit.log" 2>&1
check unit_tests $? "$work/unit.log"
"$work/build/impact" --from "$src/tests/data/tiny-bed.txt" --out "$work/impact" --threads 2 --v0 3 \
  --rest-window 0.001 --after-peak 0.0005 > "$work/impact.log" 2>&1
check "impact on the tiny bed" $? "$work/impact.log"
exit $status
