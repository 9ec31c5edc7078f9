#!/usr/bin/env bash
# Long check (ctest -L long): regenerates the shipped beds with the commands recorded in data/README.md and checks
# that the code still produces them. The runs are deterministic, so for the default build the particle states and
# contacts must match the shipped restart files exactly; the script also prints packing fraction and base force
# beside the shipped values (and, should the states differ, checks those within 0.5 % and 1 %: the spread between
# beds of the same protocol, docs/model.md).
# Usage: regenerate_data.sh BUILD_DIR   (works in a temporary folder of its own, removed when the test passes)
set -u
. "$(dirname "$0")/work_folder.sh"
build=$1
here=$(cd "$(dirname "$0")/.." && pwd)
data=$here/data
make_work_folder regenerate-data
num() { sed -n "s/.*\"$2\": \([-0-9.eE+]*\).*/\1/p" "$1"; }
# The state lines, sorted; a pair contact written as (B, A) is turned into (A, B) with A < B, its spring and tangential
# force negated (exactly: the contact law is antisymmetric), since which of the two a file names first follows the
# particles' order in memory at the last full neighbour-list build, not the physics.
state() {
  grep -E '^(BaseParticle|LinearViscoelasticSlidingFrictionInteraction|MovableWall|InfiniteWall)' "$1" |
    awk 'function neg(x) { return substr(x, 1, 1) == "-" ? substr(x, 2) : "-" x }
         $2 == "particleIds" && $3 + 0 > $4 + 0 {
           t = $3; $3 = $4; $4 = t
           for (k = 6; k <= 8; ++k) $k = neg($k)
           for (k = 12; k <= 14; ++k) $k = neg($k)
         } { print }' | sort
}
status=0
# 1. the fill (data/README.md: fill --seed 1)
"$build/fill" --seed 1 --out "$work/fill" > "$work/fill.log" 2>&1 || { echo "FAIL: fill exited $?"; tail "$work/fill.log"; exit 1; }
for k in phi_bulk phi_container fill_height_m F_base_N; do
  echo "fill $k: regenerated $(num "$work/fill/fill.json" $k), shipped $(num "$data/fill.json" $k)"
done
if diff -q <(state "$work/fill/fill.restart") <(state "$data/fill.restart") > /dev/null; then
  echo "ok: fill.restart regenerated bit for bit"
else
  echo "fill.restart differs from the shipped one; comparing its observables"
  awk -v a="$(num "$work/fill/fill.json" phi_bulk)" -v b="$(num "$data/fill.json" phi_bulk)" \
      'BEGIN{exit !((a-b)^2 < (0.005*b)^2)}' || { echo "FAIL: packing fraction off by more than 0.5 %"; status=1; }
  awk -v a="$(num "$work/fill/fill.json" F_base_N)" -v b="$(num "$data/fill.json" F_base_N)" \
      'BEGIN{exit !((a-b)^2 < (0.01*b)^2)}' || { echo "FAIL: base force off by more than 1 %"; status=1; }
fi
# 2. the release of the shipped fill for M_w = 3.4914 kg
"$build/release" --from "$data/fill.restart" --wall-mass 3.4914 --out "$work/release" > "$work/release.log" 2>&1 ||
  { echo "FAIL: release exited $?"; tail "$work/release.log"; exit 1; }
if diff -q <(state "$work/release/release.restart") <(state "$data/released-3.4914.restart") > /dev/null; then
  echo "ok: released-3.4914.restart regenerated bit for bit"
else
  echo "FAIL: released-3.4914.restart differs from what release produces from the shipped fill"; status=1
fi
exit $status
