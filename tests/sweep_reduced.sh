#!/usr/bin/env bash
# The sweep pipeline end to end on a reduced sweep: two wall masses at v0 = 10 m/s from the shipped fill,
# each released then hit, the results table written, a second call skips every finished run, and the analysis tool
# reduces a run's log to the runner's numbers. Physics checked: the heavy wall does not move (threshold 25 N against
# the grains' 3.5 N push) at rest, the peak of the reference mass is the pinned one (the same runs as the reference
# test), and the lighter wall (1.0474 kg: threshold 2.26 N < 3.5 N) yields more during the impact and lowers the peak
# (paper Fig. 8).
# Usage: sweep_reduced.sh BUILD_DIR   (works in a temporary folder of its own, removed when the test passes)
set -u
. "$(dirname "$0")/work_folder.sh"
build=$1
here=$(cd "$(dirname "$0")/.." && pwd)
make_work_folder sweep-reduced
work=$work/sweep
# (the releases at release's own rest tolerance and time step, so that the heavy wall's bed is the shipped one)
python3 "$here/drivers/sweep.py" reduced --out "$work" --bin "$build" --after-peak 0.003 --release-tolerance 1e-7 \
  --release-time-step-factor 0 --jobs 2 > "$work.log" 2>&1 ||
  { echo "FAIL: sweep exited $?"; tail -5 "$work.log"; exit 1; }
csv=$work/results.csv
[ -f "$csv" ] || { echo "FAIL: no results.csv"; exit 1; }
echo "$(cat "$csv")"
col() { awk -F, -v c="$1" -v m="$2" 'NR==1{for(i=1;i<=NF;i++) h[$i]=i; next} $(h["wall_mass_kg"])==m {print $(h[c])}' "$csv"; }
status=0
[ "$(awk 'END{print NR}' "$csv")" = 3 ] || { echo "FAIL: expected 2 rows in results.csv"; status=1; }
Fheavy=$(col F_max_N 3.4914) Flight=$(col F_max_N 1.0474) dxh=$(col dx_max_m 3.4914) dxl=$(col dx_max_m 1.0474)
# the released bed of the heavy wall is the shipped one: same peak as the pinned reference (1e-9 relative)
awk -v f="$Fheavy" 'BEGIN{exit !((f-157.64895197063925)^2 < (1e-9*157.65)^2)}' ||
  { echo "FAIL: F_max at 3.4914 kg is $Fheavy N, not the pinned 157.64895 N"; status=1; }
awk -v a="$Flight" -v b="$Fheavy" 'BEGIN{exit !(a < b)}' ||
  { echo "FAIL: the lighter wall's peak $Flight N is not below the heavy wall's $Fheavy N"; status=1; }
# during the impact both walls give a little; the light one about ten times more (measured 1.5e-4 m against 1.6e-5 m;
# required: 5 times)
awk -v a="$dxl" -v b="$dxh" 'BEGIN{exit !(a > 5*b)}' || { echo "FAIL: the light wall moved $dxl m, not 5 times more than $dxh m"; status=1; }
# resumable: a second call runs nothing
python3 "$here/drivers/sweep.py" reduced --out "$work" --bin "$build" --after-peak 0.003 --release-tolerance 1e-7 \
  --release-time-step-factor 0 > "$work.again.log" 2>&1
grep -q "4 already done, 0 to run" "$work.again.log" || { echo "FAIL: second call re-ran finished runs"; cat "$work.again.log"; status=1; }
# the sweep's own wall-clock record: both invocations, the first with the 4 runs it ran
python3 - "$work/sweep.json" <<'PY' || { echo "FAIL: sweep.json"; cat "$work/sweep.json"; status=1; }
import json, sys
inv = json.load(open(sys.argv[1]))["invocations"]
assert len(inv) == 2 and inv[0]["runs"] == 4 and inv[1]["runs"] == 0, inv
assert all(i["end"] >= i["start"] for i in inv) and inv[0]["jobs"] == 2, inv
PY
[ -n "$(col threads 1.0474)" ] || { echo "FAIL: results.csv has no threads column"; status=1; }
# the analysis tool reproduces the runner's numbers from the log
"$build/analyse" reduce "$work/reduced/M1.0474-v10" > "$work.reduce.log" 2>&1 || { echo "FAIL: analyse reduce"; cat "$work.reduce.log"; status=1; }
# what the release did to the bed under the impact (scripts/bed-depth.py): neither wall slid (at most 0.1 mm), so both
# impacts meet the shipped bed's surface on the axis, at the same height to 0.1 mm (the light wall moved 6 um) and
# between the shipped bed's surface (91.9 mm, mean) and highest grain top (94.8 mm) less a grain diameter
python3 "$here/scripts/bed-depth.py" "$work" --sweep reduced > "$work.depth.md" 2>&1 || { echo "FAIL: bed-depth.py"; cat "$work.depth.md"; status=1; }
awk -F'|' 'NR > 2 {n++; if ($3 + 0 > 0.1) bad = bad " slide " $3; z[n] = $4 + 0; if (z[n] < 85 || z[n] > 95) bad = bad " surface " $4}
           END {if (n != 2) bad = bad " rows " n; else if ((z[1] - z[2])^2 > 0.01) bad = bad " surfaces differ"; if (bad) {print bad; exit 1}}' \
    "$work.depth.md" || { echo "FAIL: bed-depth.py table:"; cat "$work.depth.md"; status=1; }
[ $status = 0 ] && echo "ok: reduced sweep: F_max $Fheavy N (3.4914 kg) and $Flight N (1.0474 kg), wall moved $dxl m"
exit $status
