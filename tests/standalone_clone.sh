#!/usr/bin/env bash
# A clone alone in a folder of its own (nothing beside it) builds and runs the README's main commands: the reference
# impact (setup.sh's job), bench on its default bed, analyse reduce on the impact's log. Usage: standalone_clone.sh
# SOURCE_DIR (its committed state is cloned).
set -u
src=$1
. "$(dirname "$0")/work_folder.sh"
make_work_folder clone
git clone -q "$src" "$work/clone" || { echo "FAIL: cannot clone $src"; exit 1; }
cd "$work/clone" || exit 1
scripts/build.sh > "$work/build.log" 2>&1 || { tail -20 "$work/build.log"; echo "FAIL: the clone does not build"; exit 1; }
./build/impact --out reference-impact > "$work/impact.log" 2>&1 || { tail "$work/impact.log"; echo "FAIL: impact"; exit 1; }
[ -s reference-impact/summary.json ] || { echo "FAIL: no summary.json"; exit 1; }
./build/bench --steps 20 --warmup 0 > "$work/bench.log" 2>&1 || { cat "$work/bench.log"; echo "FAIL: bench"; exit 1; }
./build/analyse reduce reference-impact/impact.log > "$work/reduce.log" 2>&1 || { cat "$work/reduce.log"; echo "FAIL: reduce"; exit 1; }
grep -q 'F_base' "$work/reduce.log" || { cat "$work/reduce.log"; echo "FAIL: reduce printed no F_base"; exit 1; }
echo "ok: the clone builds and runs impact, bench and analyse reduce with nothing beside it"
