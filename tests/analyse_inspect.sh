#!/bin/bash
# SPDX-License-Identifier: MIT
# `analyse inspect` on every file of tests/data/mercurydpm (MercuryDPM's own files) against the values read off their
# text (the table below), on data/fill.restart, and on a short impact's .data, .fstat and .ene made here (their
# expected values counted from the text with awk, independently of the C++ readers). A file it cannot read must give
# exit status 2 and one line. Exact comparison: inspect prints counts and the times as they are written.
# usage: analyse_inspect.sh <analyse> <impact> <source dir>
set -u
analyse=$1 impact=$2 src=$3
samples=$src/tests/data/mercurydpm
tmp=$(mktemp -d "${TMPDIR:-/tmp}/analyse_inspect.XXXXXX")
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# file | format and version | frames | particles | time range
expected='
AxisymmetricHopper.ene|.ene old-header|49|-|0..8.95
Bottom.data|.data 3-D|1|4247|0..0
CoilSelfTest.restart|.restart MercuryDPM 1.0|1|197|0.5..0.5
ConstantMassFlowMaserBoundaryMixedSpeciesSelfTest.data|.data 3-D|22|5|0..4.00000978
ForceSelfTest5.data|.data 2-D|402|2|0..1.479214905e-05
FreeFallSelfTest.ene|.ene current-header|2001|-|0..1
FreeFallSelfTest.restart|.restart MercuryDPM 1.0|1|1|1.00000000000792..1.00000000000792
HourGlass2DSelfTest.restart|.restart MercuryDPM 1.0|1|105|0.0100042666932903..0.0100042666932903
HourGlass3DSelfTest.restart|.restart MercuryDPM 1.0|1|612|0.0100042666932903..0.0100042666932903
InsertionBoundarySelfTest.ene|.ene current-header|12|-|0..0.0201
InsertionBoundarySelfTest.fstat|.fstat contact-point|12|0|0..0.0201
LeesEdwardsSelfTest.restart|.restart MercuryDPM 1.0|1|233|4.00099999999967..4.00099999999967
LiquidMigrationTwoSpeciesSelfTest.fstat|.fstat contact-point|1151|1|0..0.115
MindlinSelfTestLoading.fstat|.fstat contact-point|502|1|0..3.006
NewtonsCradleSelfTest.restart|.restart MercuryDPM 1.0|1|5|8.00009999999469..8.00009999999469
ObliqueImpactSelfTest.fstat|.fstat contact-point|402|0|0..0.0005000025
ParhamiMcKeepingParticlePairSelfTest.fstat|.fstat contact-point|102|2|0..10.0001
PolydisperseInsertionBoundarySelfTest.fstat|.fstat contact-point|26|72|0..0.5
QuaternionWallUnitTest.restart|.restart MercuryDPM 1.0|1|12|62.8399999999961..62.8399999999961
RollingOverTriangleWalls.data|.data 3-D|1002|1|0..2.001
SinterBed0.restart|.restart MercuryDPM 1.0|1|20|25.8953148325635..25.8953148325635
TimeDependentPeriodicBoundary3DSelfTest.data|.data 3-D|251|1|0..50
TimeDependentPeriodicBoundary3DSelfTest.ene|.ene current-header|251|-|0..50
TimeDependentPeriodicBoundary3DSelfTest.fstat|.fstat contact-point|251|0|0..50
TimeDependentPeriodicBoundary3DSelfTest.restart|.restart MercuryDPM 1.0|1|1|50.0000000000567..50.0000000000567
TriangleWallCubeSelfTest.ene|.ene current-header|102|-|0..1.0001
TwoParticleCollisionInteractionWithLiquidMigrationWilletViscousSelfTest.data|.data 3-D|22|2|0..0.006251331365
chute_demo_no_restart.data|.data 3-D|21|68|0..0.1
chute_periodic.fstat|.fstat centre-point|2|74|0..0.100008
chute_periodic.restart|.restart MercuryDPM restart_version 3|1|107|0.100008..0.100008
'
# files inspect must refuse, with the start of their one-line error
refused='
SinterBed1.ene|line 1: expected a header line of column names, found 2 numbers
'

check() { # file, expected last line
    local out rc last
    out=$("$analyse" inspect "$1" 2>&1)
    rc=$?
    last=$(printf '%s\n' "$out" | tail -n 1)
    [ $rc -eq 0 ] || { fail "$1: exit status $rc: $last"; return; }
    [ "$last" = "$2" ] || fail "$1: last line
  got      '$last'
  expected '$2'"
}

# every file of the folder is in one of the tables
for f in "$samples"/*; do
    name=$(basename "$f")
    [ "$name" = README.md ] && continue
    grep -q "^$name|" <<<"$expected$refused" || fail "$name: not in the test's tables"
done
while IFS='|' read -r name format frames particles range; do
    [ -n "$name" ] || continue
    check "$samples/$name" "inspect: $samples/$name: $format frames=$frames particles=$particles time=$range"
done <<<"$expected"
while IFS='|' read -r name message; do
    [ -n "$name" ] || continue
    out=$("$analyse" inspect "$samples/$name" 2>&1)
    rc=$?
    [ $rc -eq 2 ] || fail "$name: exit status $rc, expected 2"
    [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "$name: more than one line: $out"
    grep -qF "$samples/$name $message" <<<"$out" || fail "$name: error '$out', expected '$message'"
done <<<"$refused"

# our own files: the fill's restart, and a short impact's outputs
r=$src/data/fill.restart
n=$(awk '$1 == "Particles" {print $2}' "$r")
t=$(awk '$1 == "timeStep" {for (i = 1; i < NF; ++i) if ($i == "time") print $(i + 1)}' "$r")
check "$r" "inspect: $r: .restart dpm-impact 1 frames=1 particles=$n time=$t..$t"

"$impact" --after-peak 0.0005 --data-every 500 --out "$tmp/impact" >"$tmp/impact.out" 2>&1 || fail "impact: $(tail -n 1 "$tmp/impact.out")"
d=$tmp/impact/impact.data
# frames: a header line of 8 values, then N particle lines
read -r frames n t0 t1 < <(awk 'skip > 0 {--skip; next} {++f; if (f == 1) t0 = $2; t1 = $2; n = $1; skip = $1}
                                END {print f, n, t0, t1}' "$d")
check "$d" "inspect: $d: .data 3-D frames=$frames particles=$n time=$t0..$t1"
s=$tmp/impact/impact.fstat
# particles: the distinct particle indices (i, and j >= 0) of the last frame's contacts
read -r frames n t0 t1 < <(awk '/^#/ {++h; if (h % 3 == 1) {++f; if (f == 1) t0 = $2; t1 = $2; n = 0; split("", ids)}; next}
                                !($2 in ids) {ids[$2]; ++n} $3 >= 0 && !($3 in ids) {ids[$3]; ++n}
                                END {print f, n, t0, t1}' "$s")
check "$s" "inspect: $s: .fstat contact-point frames=$frames particles=$n time=$t0..$t1"
e=$tmp/impact/impact.ene
read -r rows t0 t1 < <(awk 'NR > 1 {++r; if (r == 1) t0 = $1; t1 = $1} END {print r, t0, t1}' "$e")
check "$e" "inspect: $e: .ene current-header frames=$rows particles=- time=$t0..$t1"

# a file it cannot read: exit 2, one line, nothing written
printf '1 0 0 0 0 1 1\n' >"$tmp/bad.data"
out=$("$analyse" inspect "$tmp/bad.data" 2>&1)
rc=$?
[ $rc -eq 2 ] && [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] && grep -qF "bad.data line 1: expected a frame header" <<<"$out" ||
    fail "bad.data: exit status $rc: $out"
out=$("$analyse" inspect "$tmp/impact/impact.ini" 2>&1)
[ $? -eq 2 ] || fail "impact.ini accepted: $out"

# analyse reduce on a .fstat without contacts of the chosen base wall: exit 2, one line naming the walls found
# (ObliqueImpactSelfTest.fstat: every contact has j = -1, wall 0), no JSON written
cp "$samples/ObliqueImpactSelfTest.fstat" "$tmp/oblique.fstat"
out=$("$analyse" reduce "$tmp/oblique.fstat" --wall-index 3 2>&1)
rc=$?
[ $rc -eq 2 ] && [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] && grep -qF "no contact with wall 3" <<<"$out" &&
    grep -qF "wall indices in contact: 0" <<<"$out" || fail "reduce without the base wall: exit status $rc: $out"
[ ! -e "$tmp/oblique-reduce.json" ] || fail "reduce without the base wall wrote oblique-reduce.json"
"$analyse" reduce "$tmp/oblique.fstat" --wall-index 0 >"$tmp/reduce.out" 2>&1 || fail "reduce wall 0: $(cat "$tmp/reduce.out")"

if [ $failures -ne 0 ]; then
    echo "$failures failures; the outputs are kept in $tmp"
    exit 1
fi
rm -rf "$tmp"
echo "analyse inspect: all files as expected"
