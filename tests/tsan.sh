#!/usr/bin/env bash
# Opt-in (ctest -L tsan): the threaded passes under ThreadSanitizer. Builds the unit tests and impact with clang,
# LLVM's OpenMP runtime (libomp, DPM_LIBGOMP_STATIC off) and -fsanitize=thread in a build folder of its own, then
# runs the thread and determinism cases and a two-thread impact on the tiny bed with archer (LLVM's OpenMP tool that
# tells ThreadSanitizer about OpenMP's barriers and tasks: without it every parallel region would report races);
# passes only if ThreadSanitizer reports nothing. Uninstrumented libraries (libomp, fmt, boost) are not examined.
# Usage: tsan.sh SOURCE_DIR [CLANG++]   (builds and runs in a temporary folder of its own, removed when the test passes)
set -u
. "$(dirname "$0")/work_folder.sh"
src=$1 cxx=${2:-clang++-14}
command -v "$cxx" > /dev/null || { echo "FAIL: no $cxx"; exit 1; }
llvm=$(dirname "$(readlink -f "$(command -v "$cxx")")")/../lib # libomp and libarcher beside clang
for lib in libomp.so libarcher.so; do
  [ -e "$llvm/$lib" ] || { echo "FAIL: no $llvm/$lib (LLVM's OpenMP runtime and its race-detection tool)"; exit 1; }
done
make_work_folder tsan
flags="-fsanitize=thread -fno-omit-frame-pointer"
start=$(date +%s)
cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" -DDPM_LIBGOMP_STATIC=OFF \
  -DOpenMP_CXX_FLAGS=-fopenmp=libomp -DOpenMP_CXX_LIB_NAMES=omp -DOpenMP_omp_LIBRARY="$llvm/libomp.so" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags -Wl,-rpath,$llvm" > "$work/configure.log" 2>&1 ||
  { echo "FAIL: configure"; tail -20 "$work/configure.log"; exit 1; }
nice -n 10 cmake --build "$work/build" -j2 --target unit_tests impact > "$work/build.log" 2>&1 ||
  { echo "FAIL: build"; grep -m 20 -E "error|Error" "$work/build.log"; exit 1; }
echo "built in $(( $(date +%s) - start )) s"
ldd "$work/build/impact" | grep -q "$(readlink -f "$llvm")/libomp.so\|$llvm/libomp.so" ||
  { echo "FAIL: impact is not linked with $llvm/libomp.so:"; ldd "$work/build/impact" | grep -i omp; exit 1; }
export OMP_TOOL_LIBRARIES=$llvm/libarcher.so
export TSAN_OPTIONS="ignore_noninstrumented_modules=1:halt_on_error=1:second_deadlock_stack=1"
export DPM_ADAPT_THREADS=0 # every pass on every thread
# the set-up finds races: a planted one (two threads increment one counter) must be reported
printf '%s\n' 'int main() {' '    long n = 0;' '#pragma omp parallel num_threads(2)' \
  '    for (int k = 0; k < 100000; ++k) ++n;' '    return n == 0;' '}' > "$work/race.cpp"
"$cxx" -fopenmp=libomp $flags -g "$work/race.cpp" -o "$work/race" -L"$llvm" -Wl,-rpath,"$llvm" &&
  "$work/race" > "$work/race.log" 2>&1
grep -q "WARNING: ThreadSanitizer: data race" "$work/race.log" ||
  { echo "FAIL: a planted race went unreported:"; tail -5 "$work/race.log"; exit 1; }
status=0
check() {
  local name=$1 rc=$2 log=$3
  if [ "$rc" != 0 ] || grep -q "WARNING: ThreadSanitizer\|ERROR: ThreadSanitizer" "$log"; then
    echo "FAIL: $name exited $rc"
    grep -m 1 -A 40 "WARNING: ThreadSanitizer\|ERROR: ThreadSanitizer" "$log" || tail -20 "$log"
    status=1
  else
    echo "ok: $name ($(( $(date +%s) - start )) s so far): $(tail -n 1 "$log")"
  fi
}
mkdir "$work/tmp"
export TMPDIR=$work/tmp # the tests' own temporary folders (a failed test's is kept) inside this one
(cd "$work" && "$work/build/tests/unit_tests" -sf="*test_threads.cpp,*test_determinism.cpp") > "$work/unit.log" 2>&1
check "the thread and determinism cases" $? "$work/unit.log"
grep -q "test cases: *[1-9]" "$work/unit.log" || { echo "FAIL: no test case ran"; status=1; }
OMP_TOOL_VERBOSE_INIT=stderr "$work/build/impact" --from "$src/tests/data/tiny-bed.txt" --out "$work/impact" \
  --threads 2 --v0 3 --rest-window 0.001 --after-peak 0.0005 > "$work/impact.log" 2>&1
check "a two-thread impact on the tiny bed" $? "$work/impact.log"
grep -q "Tool was started" "$work/impact.log" || { echo "FAIL: archer did not start (OMP_TOOL_LIBRARIES)"; status=1; }
exit $status
