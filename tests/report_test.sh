#!/usr/bin/env bash
# The report generator (scripts/report.py) end to end on a tiny synthetic sweep written by
# tests/data/report/make_sweep.py (the sweep runner's results.csv schema, 53 rows and 144 of the ensemble sweep,
# short impact.log files, a 13-particle impact.data). Checks:
#  - every figure is produced as a non-empty PNG;
#  - report.md's Eq. 7 alpha of the fig9 sweep is within ALPHA_TOL of the alpha the data were generated with;
#  - the monotonic-trend check says PASS on the monotonic data and FAIL (one violating pair at v0 = 10 m/s) when one
#    point is perturbed; the alpha(r_p) check says PASS; the failed run is listed;
#  - the stiff grains' Eq. 7 fit is printed beside the paper's Fig. 11 values, the soft one beside Fig. 9's;
#  - the rank trend: Kendall's tau = 1 with p = 0.0024 on six monotonic masses (exact: the normal approximation's
#    z = 15 / sqrt(6 * 5 * 17 / 18)), 0.73 = 11/15 with one point moved above two heavier walls' values;
#  - the ensemble sweep's trend (section 5): found, and recovered within its standard errors, where the synthetic
#    ensemble has one, not found where it has none; its blocked regression equal to numpy's;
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
      fig11_stiff fig12_projectile_size fig13_master_curve fig_dx_vs_mass fig_ensemble_fmax_vs_mass"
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

# 1. the monotonic synthetic sweep, with an ensemble whose F_max rises with M_w
"$py" "$gen" "$work/sweep" --ensemble trend > /dev/null
run_report "$work/sweep" "$work/report"
md=$work/report/report.md
test -s "$md" || fail "no report.md"
"$py" -c "import json,sys; json.load(open(sys.argv[1]))" "$work/report/summary.json" || fail "summary.json unreadable"
for f in $FIGS; do
    png=$work/report/$f.png
    test -s "$png" || fail "$f.png missing or empty"
    [ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "$f.png is not a PNG"
done
ok "11 PNGs"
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
! grep -q "Ensemble" "$md" && [ ! -e "$work/report-perturbed/ensemble.csv" ] &&
    [ ! -e "$work/report-perturbed/fig_ensemble_fmax_vs_mass.png" ] || fail "an ensemble section without ensemble rows"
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

# 5. the ensemble (make_sweep.py --ensemble: 8 masses x 3 fills x 3 points x v0 = 10, 5 m/s, nested Gaussian noise).
#    With a trend (6 and 3 N/kg, the release means' t about 7) the report must call it "rises" and recover it: the
#    slope within 3 of its standard errors (0.84 and 0.44 N/kg here) of the generated one; the lightest-minus-heaviest
#    difference within 3 of its standard errors of slope x (0.2606 - 3.4914 kg); the release means' Kendall p < 0.01.
#    Without one (slope 0) it must find none: verdict "no significant trend" (p >= 0.05), the slope within 3 standard
#    errors of 0, the release means' Kendall p >= 0.05. In both: n = 9 runs and 3 fills at each of the 16 (v0, mass)
#    rows of ensemble.csv, and the slope and its standard error equal to 1e-9 (relative) to numpy's least squares on
#    results.csv's release means with fill indicators. Student's t survival function: t(0.975; 20) = 2.086,
#    t(0.995; 20) = 2.845, t(0.975; 1) = 12.706 (tables, 3 decimals: 5e-5 in p).
"$py" - "$(dirname "$report")" <<'PY' || fail "Student's t survival function against the tables"
import sys
sys.path.insert(0, sys.argv[1])
from reportlib.stats import student_t_sf
for t, dof, p in ((2.086, 20, 0.025), (2.845, 20, 0.005), (12.706, 1, 0.025)):
    q = student_t_sf(t, dof)
    assert abs(q - p) < 5e-5 and abs(student_t_sf(-t, dof) - (1 - p)) < 5e-5, (t, dof, q, p)
PY
"$py" "$gen" "$work/sweep-flat" --ensemble none > /dev/null
run_report "$work/sweep-flat" "$work/report-flat"
check_ensemble() {  # SWEEP REPORT_DIR trend|none
    "$py" - "$1/results.csv" "$2" "$3" <<'PY'
import csv, json, math, sys
import numpy as np
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["sweep"] == "ensemble"]
out, kind = sys.argv[2], sys.argv[3]
ens = json.load(open(out + "/summary.json"))["checks"]["ensemble"]
SLOPE = {10.0: 6.0, 5.0: 3.0} if kind == "trend" else {10.0: 0.0, 5.0: 0.0}
table = list(csv.DictReader(open(out + "/ensemble.csv")))
assert len(table) == 16 and all(r["n_runs"] == "9" and r["n_fills"] == "3" for r in table), table
for g in ens["per_v0"]:
    v0, reg, e, kl = g["v0_mps"], g["regression"], g["effect"], g["kendall_releases"]
    s, se = reg["slope_N_per_kg"], reg["slope_se_N_per_kg"]
    assert abs(s - SLOPE[v0]) < 3 * se, (v0, s, se)
    assert abs(e["diff_N"] - SLOPE[v0] * (0.2606 - 3.4914)) < 3 * e["diff_se_N"], (v0, e)
    # paired with the heaviest mass on the same fill and point, the fill's term cancels: the lightest mass's mean
    # difference is the trend's slope x (0.2606 - 3.4914) kg within 3 of its standard errors (the release and point
    # terms remain); the heaviest is paired with itself (0 exactly)
    pr = g["masses"][-1]["paired"]
    assert pr["pairs"] == 9 and abs(pr["diff_N"] - SLOPE[v0] * (0.2606 - 3.4914)) < 3 * pr["diff_se_N"], (v0, pr)
    assert g["masses"][0]["paired"]["diff_N"] == 0 and g["masses"][0]["paired"]["negative"] == 0, g["masses"][0]
    if kind == "trend":
        assert g["verdict"] == "F_max rises with M_w" and kl["p_rise"] < 0.01, (v0, g["verdict"], kl)
    else:
        assert g["verdict"] == "no significant trend" and reg["p_two_sided"] >= 0.05 and kl["p_rise"] >= 0.05, \
            (v0, g["verdict"], reg, kl)
    # the blocked regression, independently: numpy's least squares on the release means with fill indicators
    rel = {}
    for r in rows:
        if abs(float(r["v0_mps"]) - v0) < 1e-9:
            rel.setdefault((r["fill_seed"], float(r["wall_mass_kg"])), []).append(float(r["F_max_N"]))
    keys = sorted(rel)
    fills = sorted({f for f, _ in keys})
    X = np.array([[1.0, m] + [float(f == b) for b in fills[1:]] for f, m in keys])
    y = np.array([np.mean(rel[k]) for k in keys])
    b = np.linalg.lstsq(X, y, rcond=None)[0]
    res = y - X @ b
    cov = res @ res / (len(y) - X.shape[1]) * np.linalg.inv(X.T @ X)
    assert math.isclose(b[1], s, rel_tol=1e-9) and math.isclose(math.sqrt(cov[1, 1]), se, rel_tol=1e-9), (b, s, se)
    print("ok: v0 = %g m/s, %s: %s, slope %.3g +- %.2g N/kg, p = %.2g" % (v0, kind, g["verdict"], s, se,
                                                                        reg["p_two_sided"]))
PY
}
check_ensemble "$work/sweep" "$work/report" trend || fail "the ensemble with a trend"
check_ensemble "$work/sweep-flat" "$work/report-flat" none || fail "the ensemble without a trend"
for v in 10 5; do
    grep -q "^- v0 = $v m/s: \*\*F_max rises with M_w\*\*; slope" "$work/report/report.md" ||
        fail "report.md: no rising trend at v0 = $v m/s"
    grep -q "^- v0 = $v m/s: \*\*no significant trend\*\*; slope" "$work/report-flat/report.md" ||
        fail "report.md: a trend where there is none at v0 = $v m/s"
done
grep -q "^| 10 | 0.2606 | [^|]* | 9 | 3 | " "$work/report/report.md" || fail "report.md: no n per mass in the ensemble table"
ok "ensemble: the trend found where there is one, none where there is none"

# 4. every fit fails (analyse exits non-zero): still a report, each fit named as failed with the message
run_report "$work/sweep" "$work/report-nofit" /bin/false
md=$work/report-nofit/report.md
test -s "$md" || fail "no report.md when the fits fail"
grep -q "Eq. 7, k = 1.2e5 N/m (Fig. 9): \*\*failed\*\*: analyse exited with status 1" "$md" ||
    fail "failed fit not reported"
test -s "$work/report-nofit/fig08_fmax_vs_mass.png" || fail "data figures missing when the fits fail"
ok "failed fits reported"
echo "report_test: all checks passed"
