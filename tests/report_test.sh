#!/usr/bin/env bash
# The report generator (scripts/report.py) end to end on a tiny synthetic sweep written by
# tests/data/report/make_sweep.py (the sweep runner's results.csv schema, 53 rows, short impact.log files, a
# 13-particle impact.data). Checks:
#  - every figure is produced as a non-empty PNG;
#  - report.md's Eq. 7 alpha of the fig9 sweep is within ALPHA_TOL of the alpha the data were generated with;
#  - the monotonic-trend check says PASS on the monotonic data and FAIL (one violating pair at v0 = 10 m/s) when one
#    point is perturbed; the alpha(r_p) check says PASS; the failed run is listed;
#  - the stiff grains' Eq. 7 fit is printed beside the paper's Fig. 11 values, the soft one beside Fig. 9's;
#  - the rank trend: Kendall's tau = 1 with p = 0.0024 on six monotonic masses (exact: the normal approximation's
#    z = 15 / sqrt(6 * 5 * 17 / 18)), 0.73 = 11/15 with one point moved above two heavier walls' values;
#  - Delta x of Eqs. 9-11 is by default the release's displacement plus the impact's (--dx total), the impact's alone
#    with --dx impact;
#  - with an analyse that exits non-zero, the report is still written and names each fit as failed.
# Usage: report_test.sh REPORT_PY ANALYSE_BIN   (works in a temporary folder of its own, removed when the test passes)
# The report reads its inputs with analysis/python/dpmimpact (numpy, pandas): it runs with the first Python 3 that has
# them, $DPM_PYTHON when set, else python3 on PATH, else /usr/bin/python3 (where Debian's python3-numpy and
# python3-pandas install, when PATH's python3 is another), as analysis/python/tests/run_tests.sh chooses.
#
# ALPHA_TOL: the synthetic fig9 data have alpha = 1.45 over ten speeds 1.4-15.3 m/s with 0.15 N of Gaussian noise
# (fixed seed); the fit gives 1.455 +- 0.006. 0.02 is about three of the fit's own standard uncertainties: loose
# enough for a change of the fitter's start or weighting, while the paper's 1.36 (what a report would show if it
# printed the paper's value or fitted the wrong column) is 0.09 away, 15 uncertainties.
set -eu
. "$(dirname "$0")/work_folder.sh"
report=$1 analyse=$2
here=$(cd "$(dirname "$0")" && pwd)
gen=$here/data/report/make_sweep.py
ALPHA_GEN=1.45 ALPHA_TOL=0.02
FIGS="fig04_snapshots fig06_reference_force fig07_force_vs_time fig08_fmax_vs_mass fig09_fmax_vs_v fig10_collapse
      fig11_stiff fig12_projectile_size fig13_master_curve fig_dx_vs_mass"
fail() { echo "FAIL: $*"; exit 1; }
ok() { echo "ok: $*"; }
py=""
for p in ${DPM_PYTHON:-} python3 /usr/bin/python3; do
    if "$p" -c "import numpy, pandas" 2>/dev/null; then py=$p; break; fi
done
[ -n "$py" ] || fail "no python3 with numpy and pandas (scripts/install-deps.sh installs python3-numpy python3-pandas)"
run_report() {  # SWEEP OUT [ANALYSE] [OPTIONS...]
    local sweep=$1 out=$2 an=${3:-$analyse}
    shift $(($# < 3 ? $# : 3))
    "$py" "$report" "$sweep" --out "$out" --analyse "$an" "$@" > "$out.log" 2>&1 ||
        { cat "$out.log"; fail "report.py exited with status $? on $sweep"; }
}
make_work_folder report

# 1. the monotonic synthetic sweep
"$py" "$gen" "$work/sweep" > /dev/null
run_report "$work/sweep" "$work/report"
md=$work/report/report.md
test -s "$md" || fail "no report.md"
"$py" -c "import json,sys; json.load(open(sys.argv[1]))" "$work/report/summary.json" || fail "summary.json unreadable"
for f in $FIGS; do
    png=$work/report/$f.png
    test -s "$png" || fail "$f.png missing or empty"
    [ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "$f.png is not a PNG"
done
ok "10 PNGs"
! grep -q "Not produced" "$md" || fail "a figure was not produced: $(grep -m1 'Not produced' "$md")"
alpha=$(sed -n 's/^| Eq\. 7 soft: α | \([0-9.]*\) ± .*/\1/p' "$md")
[ -n "$alpha" ] || fail "no 'Eq. 7 soft: α' row in report.md"
"$py" -c "import sys; a,g,t=map(float,sys.argv[1:]); sys.exit(abs(a-g)>t)" "$alpha" $ALPHA_GEN $ALPHA_TOL ||
    fail "fitted alpha $alpha is not within $ALPHA_TOL of $ALPHA_GEN"
ok "alpha = $alpha (generated with $ALPHA_GEN, tolerance $ALPHA_TOL)"
grep -q "^### PASS: F_max falls monotonically as M_w falls, for every v0" "$md" || fail "monotonic check is not PASS"
grep -q "^- v0 = 10 m/s: PASS, 0 of 5 adjacent pairs violate it" "$md" || fail "monotonic detail at v0 = 10 m/s"
ok "monotonic check PASS on monotonic data"
grep -q "^- v0 = 10 m/s: PASS.*Kendall's τ(M_w, F_max) = 1.00 (one-sided p = 0.0024" "$md" ||
    fail "monotonic data: Kendall's tau is not 1.00 with p = 0.0024"
ok "Kendall's tau 1.00 on monotonic data"
grep -q "^### PASS: alpha does not depend on r_p" "$md" || fail "alpha(r_p) check is not PASS"
ok "alpha(r_p) check PASS"
# the stiff grains' Eq. 7 fit is compared with the paper's Fig. 11 fit (a = 10.11), the soft one with Fig. 9's (2.49)
grep -A4 '^\$ .*analyse fit eq7 eq7_stiff.csv' "$md" | grep -q '^  a .* paper 10.11 ' ||
    fail "the stiff Eq. 7 fit is not compared with the paper's a = 10.11"
grep -A4 '^\$ .*analyse fit eq7 eq7_soft.csv' "$md" | grep -q '^  a .* paper 2.49 ' ||
    fail "the soft Eq. 7 fit is not compared with the paper's a = 2.49"
ok "Eq. 7 fits compared with the paper's soft and stiff values"
grep -q 'fig9 `v20.0000` (status failed' "$md" || fail "the failed run is not listed"
ok "failed run listed"

# 2. one point perturbed: F_max(0.5819 kg) > F_max(1.3966 kg) at v0 = 10 m/s
"$py" "$gen" "$work/sweep-perturbed" --perturb > /dev/null
run_report "$work/sweep-perturbed" "$work/report-perturbed"
md=$work/report-perturbed/report.md
grep -q "^### FAIL: F_max falls monotonically as M_w falls, for every v0" "$md" || fail "perturbed: check is not FAIL"
grep -q "^- v0 = 10 m/s: FAIL, 1 of 5 adjacent pairs violate it; largest excess .* from 1.3966 kg .* to 0.5819 kg" \
    "$md" || fail "perturbed: the violating pair is not reported"
grep -q "^- v0 = 10/√4 m/s: PASS, 0 of 5" "$md" || fail "perturbed: v0 = 5 m/s should still PASS"
grep -q "^- v0 = 10 m/s: FAIL.*Kendall's τ(M_w, F_max) = 0.73 " "$md" || fail "perturbed: Kendall's tau is not 0.73"
ok "Kendall's tau 0.73 with one perturbed point"
ok "monotonic check FAIL with one perturbed point"

# 3. Delta x of Eq. 9: by default (--dx total) the release's displacement plus the impact's, with --dx impact the
#    impact's alone. With a release column equal to the impact's displacement, Delta x doubles: the fitted Delta x_0
#    doubles (2 within 1 %; the fit is linear in Delta x_0 and the same points are fitted) and zeta stays. Without
#    the release's column (the sweep of 1.) the default equals --dx impact and says so in a note.
dx0() { sed -n 's/^| Eq\. 9: Δx_0 \[m\] | \([0-9.e+-]*\) ± .*/\1/p' "$1"; }
mkdir -p "$work/sweep-release"
cp -r "$work/sweep/." "$work/sweep-release/"
"$py" - "$work/sweep/results.csv" "$work/sweep-release/results.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
with open(sys.argv[2], "w", newline="") as fh:
    w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()) + ["dx_release_m"])
    w.writeheader()
    for r in rows:
        w.writerow(dict(r, dx_release_m=r["dx_max_m"]))
PY
run_report "$work/sweep-release" "$work/report-total"
run_report "$work/sweep-release" "$work/report-impact" "$analyse" --dx impact
a=$(dx0 "$work/report-impact/report.md") b=$(dx0 "$work/report-total/report.md") c=$(dx0 "$work/report/report.md")
[ -n "$a" ] && [ -n "$b" ] && [ -n "$c" ] || fail "no Eq. 9 Delta x_0 row (impact '$a', total '$b', no release '$c')"
"$py" -c "import sys; a,b=map(float,sys.argv[1:]); sys.exit(abs(b/a-2)>0.02)" "$a" "$b" ||
    fail "default --dx total: Delta x_0 $b is not twice the --dx impact one, $a"
[ "$a" = "$c" ] || fail "without dx_release_m the default's Delta x_0 $c is not the impact's $a"
grep -q "release's and the impact's together" "$work/report-total/report.md" || fail "default (total): caption"
grep -q "displacement during the impact alone (\`--dx impact\`)" "$work/report-impact/report.md" ||
    fail "--dx impact: caption"
grep -q "^- 12 of 12 table1 runs have no dx_release_m" "$work/report/report.md" ||
    fail "no note that the table1 runs lack dx_release_m"
ok "Delta x is by default release + impact (Delta x_0 $a -> $b), --dx impact the impact's"

# 4. every fit fails (analyse exits non-zero): still a report, each fit named as failed with the message
run_report "$work/sweep" "$work/report-nofit" /bin/false
md=$work/report-nofit/report.md
test -s "$md" || fail "no report.md when the fits fail"
grep -q "Eq. 7, k = 1.2e5 N/m (Fig. 9): \*\*failed\*\*: analyse exited with status 1" "$md" ||
    fail "failed fit not reported"
test -s "$work/report-nofit/fig08_fmax_vs_mass.png" || fail "data figures missing when the fits fail"
ok "failed fits reported"
echo "report_test: all checks passed"
