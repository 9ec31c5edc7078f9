#!/usr/bin/env bash
# The repository needs nothing outside it. Usage: standalone.sh SOURCE_DIR BENCH_PROGRAM
#  - no tracked file refers to a folder beside the repository (the shared folder of its development);
#  - the restart files in data/ record their names without a folder;
#  - bench, given no bed, finds its default bed in data/ (run from a folder of its own).
set -u
src=$1 bench=$2
. "$(dirname "$0")/work_folder.sh"
make_work_folder standalone
status=0
beside='\.\./'"shared" # (spelled in two parts, so that this file does not match it)
refs=$(git -C "$src" grep -I -l "$beside" -- . 2>/dev/null || true)
if [ -n "$refs" ]; then echo "FAIL: tracked files refer to a folder beside the repository:"; echo "$refs"; status=1; fi
for f in "$src"/data/*.restart; do
  name=$(head -1 "$f" | awk '{for (i = 1; i < NF; ++i) if ($i == "name") print $(i + 1)}')
  case "$name" in
    */*|"") echo "FAIL: $f records the name '$name' (a folder, or none)"; status=1 ;;
  esac
done
cd "$work" || exit 1
if ! "$bench" --steps 20 --warmup 0 > bench.log 2>&1; then echo "FAIL: bench without --from:"; cat bench.log; status=1; fi
grep -q 'bench: N=12568 ' bench.log || { echo "FAIL: bench's default bed is not the shipped 12 568 grains"; status=1; }
left=$(ls -A | grep -v '^bench.log$' || true)
[ -z "$left" ] || { echo "FAIL: bench left files in its working folder: $left"; status=1; }
[ $status -eq 0 ] && echo "ok: no reference outside the repository; data/ names relative; bench's default bed shipped"
exit $status
