#!/usr/bin/env bash
# Opt-in (ctest -L liggghts): this code against the peer LIGGGHTS on the shipped bed data/bed-12568.txt with the same
# scene (scripts/validate-liggghts.sh): --damping constant at the slowest and the fastest speed of Table I (10/sqrt(8)
# and 10 m/s). Fails when W* differs by more than 1 %, F_base^max by more than 15 % or its time after the contact by
# more than 20 % between the two codes, when this code's movable wall moves by more than 1 um, or when the two
# placements differ by more than 10 um, or F_base differs step by step by more than 0.005 N at rest or 2e-4 F_max over
# the first 500 steps of the impact (the tolerances and their reasons: docs/validation.md). Then the negative control:
# this code's --damping reduced-mass run at 10 m/s against LIGGGHTS's constant-damping one must fail the step-by-step
# check (else the check could not tell the damping modes apart). The full set (both damping modes, four speeds) is
# scripts/validate-liggghts.sh OUT.
# Installs Debian's liggghts when missing (needs root); skipped otherwise. Usage: liggghts_validation.sh BUILD_DIR
set -u
build=$(cd "${1:?usage: liggghts_validation.sh BUILD_DIR}" && pwd)
here=$(cd "$(dirname "$0")/.." && pwd)
[ -x "$build/impact" ] || { echo "FAIL: no $build/impact (build first)"; exit 1; }
if ! command -v liggghts >/dev/null; then
  [ "$(id -u)" = 0 ] ||
    { echo "SKIP: liggghts is not installed and installing it needs root (apt-get install liggghts)"; exit 77; }
  echo "installing Debian's liggghts"
  export DEBIAN_FRONTEND=noninteractive
  { apt-get install -y --no-install-recommends liggghts ||
    { apt-get update && apt-get install -y --no-install-recommends liggghts; }; } > /dev/null 2>&1 ||
    { echo "SKIP: apt-get install liggghts failed (no package source?)"; exit 77; }
fi
python3 -c 'import math' || { echo "FAIL: no python3"; exit 1; }
. "$here/tests/work_folder.sh"
make_work_folder liggghts-validation
DPM_BUILD=$build "$here/scripts/validate-liggghts.sh" "$work/runs" --damping constant \
  --speeds "3.5355339059327378 10" --check || { echo "FAIL: the two codes differ beyond the tolerances"; exit 1; }
# negative control: the damping modes crossed
cross=$work/crossed/constant-v10
mkdir -p "$cross"
"$build/impact" --from "$here/data/bed-12568.txt" --damping reduced-mass --v0 10 --after-peak 0.003 --threads 1 \
  --no-restart --eta 1e4 --out "$cross/ours" > "$work/crossed.stdout" 2>&1 ||
  { echo "FAIL: impact --damping reduced-mass exited $?"; exit 1; }
ln -s "$work/runs/constant-v10/liggghts" "$cross/liggghts"
if python3 "$here/scripts/validate-liggghts.py" "$work/crossed" --check > "$work/crossed.txt"; then
  cat "$work/crossed.txt"
  echo "FAIL: reduced-mass damping against LIGGGHTS's constant damping passed the check"; exit 1
fi
grep -q "FAIL: .*first 500 steps" "$work/crossed.txt" ||
  { cat "$work/crossed.txt"; echo "FAIL: the crossed damping modes did not fail the step-by-step check"; exit 1; }
echo "negative control: $(grep -c '^FAIL' "$work/crossed.txt") check(s) fail with the damping modes crossed," \
  "as they must"
echo "PASS"
