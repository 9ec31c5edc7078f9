#!/usr/bin/env bash
# prepare's base lowering mobilises the walls' friction (Janssen's assumption): on a small settled bed, lowering the
# base by 1 mm with grain-wall friction 1 moves weight from the base to the side walls, the base ends exactly 1 mm
# lower, and the bed is in static equilibrium (base force + what the side walls carry = the weight). A second prepare,
# killed (SIGKILL) while the base is being lowered and continued with --resume, ends with the same particle and wall
# states bit for bit (the protocol's options come from the checkpoint).
# Usage: prepare_protocol.sh SMALL_BED_FOLDER_FILE PREPARE_PROGRAM
#   SMALL_BED_FOLDER_FILE names the folder that holds fill.restart and fill.json of
#   `fill --N 2000 --seed 3 --restitution 0.5 --settle-tolerance 1e-6` (the small_bed test, small_bed.sh); the bed is
#   copied into this test's temporary folder, removed when the test passes
set -u
. "$(dirname "$0")/kill_after_checkpoint.sh"
. "$(dirname "$0")/work_folder.sh"
prepare=$2
filldir=$(cat "$1" 2>/dev/null) || { echo "FAIL: no settled bed: $1 missing (run the small_bed test first)"; exit 1; }
[ -f "$filldir/fill.json" ] || { echo "FAIL: no settled bed in $filldir (run the small_bed test first)"; exit 1; }
make_work_folder prepare-protocol
cp -r "$filldir" "$work/fill"
pargs="--from $work/fill/fill.restart --wall-friction 1 --base-drop 1e-3 --drop-speed 0.02 --settle-tolerance 1e-6"
pargs="$pargs --checkpoint-every 0.01"
"$prepare" $pargs --out "$work/prep" > "$work/prep.log" 2>&1 || { echo "FAIL: prepare exited $?"; tail -3 "$work/prep.log"; exit 1; }
# the same, killed 20 ms into the 50 ms of lowering (after its second checkpoint), then resumed
t0=$(awk '/^timeStep/ {print $4}' "$work/fill/fill.restart")
killedAt=$(kill_after_checkpoint "$work/killed/prepare.restart" "$(awk -v t="$t0" 'BEGIN{print t + 0.02}')" "$work/killed.log" \
  "$prepare" $pargs --out "$work/killed")
"$prepare" --out "$work/killed" --resume > "$work/resumed.log" 2>&1 || { echo "FAIL: resume exited $?"; tail -3 "$work/resumed.log"; exit 1; }
num() { sed -n "s/.*\"$2\": \([-0-9.eE+]*\).*/\1/p" "$1"; }
W=$(num "$work/fill/fill.json" weight_N)
F0=$(num "$work/fill/fill.json" F_base_N) S0=$(num "$work/fill/fill.json" side_walls_Fz_N)
F1=$(num "$work/prep/prepare.json" F_base_N) S1=$(num "$work/prep/prepare.json" side_walls_Fz_N)
Z=$(num "$work/prep/prepare.json" base_z_m)
echo "weight $W N; fill: base $F0 N, side walls $S0 N; after the drop: base $F1 N, side walls $S1 N, base at z = $Z m"
status=0
# settled to E_kin < 1e-6 M g d: the residual imbalance is far below 1 % of the weight (tolerance: 1 %)
for pair in "$F0 $S0" "$F1 $S1"; do
  awk -v w="$W" -v p="$pair" 'BEGIN{split(p,a," "); d=a[1]+a[2]-w; exit !(d*d < (0.01*w)^2)}' ||
    { echo "FAIL: base + side walls ($pair) differ from the weight $W N by more than 1 %"; status=1; }
done
# the drop must move at least 0.5 % of the weight onto the walls: this bed is only 1.7 cm deep, its side walls' normal
# loads are 0.25 N (16 % of the weight), so even full mobilisation (mu = 1) moves little; measured about 0.9 %.
# Without the drop nothing moves (the fill's walls carry 0.4 %).
awk -v a="$S1" -v b="$S0" -v w="$W" 'BEGIN{exit !(a - b > 0.005*w)}' ||
  { echo "FAIL: the side walls carry $S1 N after the drop, not 0.5 % of the weight more than $S0 N"; status=1; }
# the lowering's last step lands the base at -1 mm: exact but for rounding (1 nm, 1e-6 of the drop)
awk -v z="$Z" 'BEGIN{exit !((z + 1e-3)^2 < 1e-18)}' || { echo "FAIL: base at $Z m, not -1e-3 m"; status=1; }
state() { grep -E '^(BaseParticle|MovableWall|InfiniteWall|timeStep)' "$1" | sort; }
if ! diff -q <(state "$work/prep/prepare.restart") <(state "$work/killed/prepare.restart") > /dev/null; then
  echo "FAIL: killed at t = $killedAt s and resumed, the final state differs from the uninterrupted run"; status=1
else
  echo "ok: killed at t = $killedAt s during the lowering, resumed: the same final state bit for bit"
fi
[ $status = 0 ] && echo "ok: the base drop moved $(awk -v a="$S1" -v b="$S0" -v w="$W" 'BEGIN{printf "%.1f", 100*(a-b)/w}') % of the weight onto the side walls"
exit $status
