#!/usr/bin/env bash
# --damping reaches the contacts of a bed built from an 'x y z r' bed file in impact and release: the release writes
# the mode into its restart's species, and the impact's peak changes with it (on the tiny bed, about 225 N with one
# constant gamma against 188 N with Eq. 4's gamma per pair's reduced mass; the same peak would mean the option was
# ignored). W* at rest is the same to 1e-4 (the dashpots do no work in a bed at rest).
# Usage: damping_bed_file.sh IMPACT_PROGRAM RELEASE_PROGRAM BED_FILE   (works in a temporary folder of its own)
set -u
. "$(dirname "$0")/work_folder.sh"
impact=$1 release=$2 bed=$3
make_work_folder damping-bed-file
num() { sed -n "s/.*\"$2\": \([-0-9.eE+]*\).*/\1/p" "$1"; }
status=0
for d in constant reduced-mass; do
  "$impact" --from "$bed" --damping $d --threads 1 --out "$work/impact-$d" > "$work/impact-$d.log" 2>&1 ||
    { echo "FAIL: impact --damping $d exited $?"; tail -2 "$work/impact-$d.log"; exit 1; }
  "$release" --from "$bed" --damping $d --wall-mass 3 --threads 1 --out "$work/release-$d" > "$work/release-$d.log" 2>&1 ||
    { echo "FAIL: release --damping $d exited $?"; tail -2 "$work/release-$d.log"; exit 1; }
done
for pair in "constant CONSTANT" "reduced-mass REDUCED_MASS"; do
  set -- $pair
  grep -q "^LinearViscoelasticSlidingFrictionSpecies .* $2\b" "$work/release-$1/release.restart" ||
    { echo "FAIL: release --damping $1 did not write a $2 species"; status=1; }
done
Fc=$(num "$work/impact-constant/summary.json" F_max_N) Fr=$(num "$work/impact-reduced-mass/summary.json" F_max_N)
Wc=$(num "$work/impact-constant/summary.json" W_star_N) Wr=$(num "$work/impact-reduced-mass/summary.json" W_star_N)
awk -v a="$Fc" -v b="$Fr" 'BEGIN{exit !((a-b)^2 > (0.01*a)^2)}' ||
  { echo "FAIL: the peaks $Fc N and $Fr N differ by less than 1 %: --damping did not reach the impact's contacts"; status=1; }
awk -v a="$Wc" -v b="$Wr" 'BEGIN{exit !((a-b)^2 < (1e-4*a)^2)}' || { echo "FAIL: W* $Wc N against $Wr N"; status=1; }
[ $status = 0 ] && echo "ok: F_max $Fc N (constant) against $Fr N (reduced-mass), W* $Wc N and $Wr N; species modes written"
exit $status
