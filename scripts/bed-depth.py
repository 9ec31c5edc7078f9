#!/usr/bin/env python3
"""What the release does to the bed under the impact, per Table I wall mass (docs/reproduction.md).

Usage: python3 scripts/bed-depth.py SWEEP_OUT [--v0 10] [--sweep table1]

For every done impact of the sweep (default table1) at the chosen v0 (default 10 m/s), prints the wall mass, the wall's slide during the
release (release.json dx_final_m), the height of the bed surface on the impact axis (summary.json: the projectile's
centre at its first contact, z_place_m, minus its radius), the peak time after contact and F_base^max. Reads
SWEEP_OUT/results.csv and each run's summary.json; Python 3 standard library only.
"""
import argparse
import csv
import json
import math
import sys
from pathlib import Path


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep_out")
    ap.add_argument("--v0", type=float, default=10.0, help="nominal impact speed v0 [m/s] (default 10)")
    ap.add_argument("--sweep", default="table1", help="which sweep's rows (default table1)")
    a = ap.parse_args()
    out = Path(a.sweep_out)
    res = out / "results.csv"
    if not res.exists():
        sys.exit("bed-depth: no results table %s" % res)
    rows = []
    with open(res, newline="") as f:
        for r in csv.DictReader(f):
            if r.get("sweep") != a.sweep or r.get("status") != "done":
                continue
            try:
                v0, m = float(r["v0_mps"]), float(r["wall_mass_kg"])
            except (KeyError, ValueError):
                continue
            if not math.isclose(v0, a.v0, rel_tol=1e-3):
                continue
            s = json.load(open(out / r["dir"] / "summary.json"))
            rp = float(s.get("input_projectile-radius", 0.005))
            dx = float(r["dx_release_m"]) if r.get("dx_release_m") not in (None, "") else float("nan")
            rows.append((m, dx, s["z_place_m"] - rp, s["t_peak_s"], s["F_max_N"]))
    if not rows:
        sys.exit("bed-depth: no done %s impact at v0 = %g m/s in %s" % (a.sweep, a.v0, res))
    print("| M_w [kg] | slide in the release [mm] | bed surface on the impact axis [mm] | t_peak [ms] | F_base^max [N] |")
    print("|---|---|---|---|---|")
    for m, dx, z, tp, fm in sorted(rows, reverse=True):
        print("| %.4f | %.2f | %.1f | %.3f | %.1f |" % (m, dx * 1e3, z * 1e3, tp * 1e3, fm))


if __name__ == "__main__":
    main()
