#!/usr/bin/env bash
# scripts/wall-stress.py on a short impact of the shipped released bed (M_w = 3.4914 kg, v0 = 10 m/s, stopped 2 ms
# after the peak, which comes 1.2 ms after contact): the walls' forces at rest must be what a bed at rest in this box
# carries, and the script must find the peak.
#  1. the base's normal force over the .fstat frames at rest equals summary.json's W* within 0.1 %: W* is the mean of
#     impact.log's F_base over the same rest window at every step, the frames sample it every 100 steps, and the bed at
#     rest moves its base force by about 0.02 % (F_base_rest_sd); a wrong wall index or sign is off by 60 % or more;
#  2. vertical balance, the grains' weight plus nothing: base force + the side walls' upward friction = weight_N
#     within 0.1 % (the grains at rest have no acceleration to speak of: the residual is 0.01 % on this bed), i.e.
#     the walls carry 1 - W*/weight of the weight (0.6 %) by friction and nothing else pushes on the bed;
#  3. horizontal balance: the walls' total forces (normal and friction) in x and in y sum to zero within 0.1 % of
#     the weight (the same reason);
#  4. the two y walls carry equal loads within the bed's asymmetry: |F_y0 - F_yY| at most three standard deviations
#     of the difference of two sums of n independent contact forces with the measured coefficient of variation,
#     mean x sqrt(cv0^2/n0 + cv1^2/n1) (about 250 contacts a wall; force chains correlate them, so this is loose only
#     by the factor three; on this bed the difference is 5.4 % of the mean, the bound 37 %: a wall's contacts
#     lost or counted twice fail it);
#  5. K = sigma_wall / sigma_base at rest on each side wall (the heavy wall holds: the bed fills the box) lies in
#     [K_a / 2, K_p] of Rankine's active and passive states, K_a = (1 - sin phi) / (1 + sin phi) = 1 / K_p, with
#     phi = 30 deg, above the bulk friction angle of packings of spheres with grain friction 0.25 (about 20-25 deg;
#     K_a falls and K_p grows with phi, so a larger phi only widens the range). The factor 1/2: sigma_wall is the
#     mean over the bed's height, sigma_base the stress at the bottom; the vertical stress grows with depth, between
#     linearly (no wall friction: the mean is half the bottom's) and saturated (Janssen: the mean equals it), so the
#     measured ratio lies between K/2 and K. Range [0.167, 3.0]; this bed gives 0.41-0.45.
#  6. the peak: the .fstat frame of the largest base force after contact lies within 5 % below F_max of summary.json
#     (the frames come every 100 steps, which loses 1.2 % of the peak, docs/speed-accuracy.md; the rest force, 6 %
#     of F_max, would fail it), and the movable wall carries more at the peak than at rest.
# Usage: wall_stress.sh IMPACT_BIN REPO   (a temporary folder of its own, removed when the test passes)
set -eu
. "$(dirname "$0")/work_folder.sh"
impact=$1 repo=$2
make_work_folder wall-stress
"$impact" --from "$repo/data/released-3.4914.restart" --after-peak 0.002 --no-restart --threads 1 \
    --out "$work/imp" > "$work/impact.log" 2>&1 || { tail -3 "$work/impact.log"; echo "FAIL: impact"; exit 1; }
/usr/bin/python3 "$repo/scripts/wall-stress.py" "$work/imp" --out "$work/ws" > "$work/ws.log" 2>&1 ||
    { cat "$work/ws.log"; echo "FAIL: wall-stress.py exited with status $?"; exit 1; }
for f in wall-stress-runs.csv wall-stress-frames.csv wall-stress-run.png; do
    test -s "$work/ws/$f" || { echo "FAIL: $f missing or empty"; exit 1; }
done
/usr/bin/python3 - "$work/ws/wall-stress-runs.csv" <<'EOF'
import csv, math, sys
def value(v):
    try:
        return float(v)
    except ValueError:  # the run's path, True/False, and '' for a time that does not exist (a wall that never moves)
        return v
r = {k: value(v) for k, v in next(csv.DictReader(open(sys.argv[1]))).items()}
bad = []
def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    ok or bad.append(what)
W, ws = r["weight_N"], r["W_star_N"]
check(abs(r["F_base_rest_N"] - ws) <= 1e-3 * ws,
      "base force at rest %.5f N = W* %.5f N within 0.1 %% (frames' sd %.2g N)" % (r["F_base_rest_N"], ws,
                                                                                 r["F_base_rest_sd_N"]))
up = -r["Fz_friction_rest_N"]  # the walls' friction pushes the grains up; on the walls it points down
check(abs(r["F_base_rest_N"] + up - W) <= 1e-3 * W,
      "vertical: base %.5f N + wall friction %.5f N = weight %.5f N within 0.1 %%" % (r["F_base_rest_N"], up, W))
check(up > 0, "the side walls carry part of the weight by friction (%.4f N, W*/weight = %.4f)" % (up, ws / W))
for ax in ("x", "y"):
    check(abs(r["F%s_net_rest_N" % ax]) <= 1e-3 * W, "%s: the walls' forces on the bed sum to %.2g N (within 0.1 %% "
          "of the weight)" % (ax, r["F%s_net_rest_N" % ax]))
f0, f1 = r["F_y0_rest_N"], r["F_yY_rest_N"]
sd = 0.5 * (f0 + f1) * math.sqrt(r["cv_fn_y0_rest"] ** 2 / r["n_y0_rest"] + r["cv_fn_yY_rest"] ** 2 / r["n_yY_rest"])
check(f0 > 0 and f1 > 0 and abs(f0 - f1) <= 3 * sd,
      "y walls: %.4f N and %.4f N, difference %.4f N <= 3 x %.4f N (n = %.0f, %.0f contacts, cv %.2f, %.2f)"
      % (f0, f1, abs(f0 - f1), sd, r["n_y0_rest"], r["n_yY_rest"], r["cv_fn_y0_rest"], r["cv_fn_yY_rest"]))
s = math.sin(math.radians(30))
lo, hi = (1 - s) / (1 + s) / 2, (1 + s) / (1 - s)
for w in ("y0", "yY", "x0", "mw"):
    k = r["K_%s_rest" % w]
    check(lo <= k <= hi, "K at rest, wall %s: %.3f in [K_a/2, K_p] = [%.3f, %.3f]" % (w, k, lo, hi))
fp, fm = r["fstat_F_base_peak_N"], r["F_max_N"]
check(0.95 * fm <= fp <= fm * (1 + 1e-9), "peak: .fstat frame %.2f N within 5 %% below F_max %.2f N" % (fp, fm))
check(r["F_mw_peak_N"] > r["F_mw_rest_N"], "the movable wall carries %.2f N at the peak, %.2f N at rest"
      % (r["F_mw_peak_N"], r["F_mw_rest_N"]))
sys.exit(1 if bad else 0)
EOF
