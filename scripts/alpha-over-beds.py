#!/usr/bin/env python3
"""Eq. 7's exponent alpha over several beds, speed ranges and with W* free or held: its spread, not one fit.

  scripts/alpha-over-beds.py --analyse build/analyse SWEEP_DIR [SWEEP_DIR ...] [--min-speed 1.5] [--out FILE.csv]

Each SWEEP_DIR is a fig9 sweep (drivers/sweep.py fig9 --from BED --out SWEEP_DIR) on one bed. For each it fits
Eq. 7, F_max = a v^alpha + W*, with `analyse fit eq7` to the impact speeds v_impact_mps: over all speeds and over
v >= --min-speed, once with W* free and once held at the bed's measured rest value (the mean W_star_N of its runs).
Prints one row per bed and fit, then alpha's mean and standard deviation over the beds per fit.
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile


def fit(analyse, rows, fix_wstar=None):
    with tempfile.TemporaryDirectory(prefix="dpm-alpha-") as d:
        path = os.path.join(d, "fig9.csv")
        with open(path, "w") as f:
            f.write("v,F\n" + "".join(f"{v!r},{F!r}\n" for v, F in rows))
        cmd = [analyse, "fit", "eq7", path, "--v", "v", "--F", "F", "--out", os.path.join(d, "fit.json")]
        if fix_wstar is not None:
            cmd += ["--fix-wstar", repr(fix_wstar)]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise SystemExit(f"error: {' '.join(cmd[:3])}: {r.stderr.strip() or 'failed'}")
        return json.load(open(os.path.join(d, "fit.json")))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweeps", nargs="+")
    ap.add_argument("--analyse", required=True, help="the analyse program (build/analyse)")
    ap.add_argument("--min-speed", type=float, default=1.5, help="the lower end of the sub-range [m/s]")
    ap.add_argument("--out", help="write the rows as CSV")
    a = ap.parse_args()
    out, alphas = [], {}
    for sweep in a.sweeps:
        path = os.path.join(sweep, "results.csv")
        try:
            runs = [r for r in csv.DictReader(open(path)) if r["sweep"] == "fig9" and r["status"] == "done"]
        except OSError as e:
            raise SystemExit(f"error: '{path}': {e.strerror}")
        if len(runs) < 4:
            raise SystemExit(f"error: '{path}' has {len(runs)} finished fig9 runs; a fit needs at least 4")
        pts = sorted((float(r["v_impact_mps"]), float(r["F_max_N"])) for r in runs)
        wstar = statistics.fmean(float(r["W_star_N"]) for r in runs)
        for rng, sel in (("all", pts), (f">= {a.min_speed:g}", [p for p in pts if p[0] >= a.min_speed * (1 - 1e-2)])):
            for how, fix in (("W* free", None), ("W* held", wstar)):
                j = fit(a.analyse, sel, fix)
                row = dict(bed=os.path.basename(os.path.normpath(sweep)), speeds=rng, points=len(sel), wstar=how,
                           alpha=j["alpha"], alpha_se=j.get("alpha_sigma", float("nan")), a=j["a"],
                           W_star_N=j["W_star_N"], W_star_rest_N=wstar)
                out.append(row)
                alphas.setdefault((rng, how), []).append(j["alpha"])
                print(f"{row['bed']}: v {rng} m/s ({len(sel)} speeds), {how}: alpha = {j['alpha']:.3f} +- "
                      f"{row['alpha_se']:.3f}, a = {j['a']:.3g}, W* = {j['W_star_N']:.3g} N (rest {wstar:.3f} N)")
    for (rng, how), v in alphas.items():
        sd = statistics.stdev(v) if len(v) > 1 else float("nan")
        print(f"over {len(v)} beds: v {rng} m/s, {how}: alpha = {statistics.fmean(v):.3f}, sd {sd:.3f}, "
              f"range {min(v):.3f}-{max(v):.3f}")
    if a.out:
        with open(a.out, "w", newline="") as f:
            w = csv.DictWriter(f, list(out[0]))
            w.writeheader()
            w.writerows(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
