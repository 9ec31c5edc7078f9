#!/usr/bin/env python3
"""The releases' time step against the impacts it leads to: table1's F_max from releases at t_c/50 (the reference
table, docs/data/table1-release-dt50.csv) against a sweep's results.csv (releases at another step).

  scripts/release-step-chart.py SWEEP/results.csv [--reference docs/data/table1-release-dt50.csv] [--out PNG]

Walls that held in the release (dx_release <= 1 mm in SWEEP) are compared mass by mass: their release barely moves
the bed, so the two steps give nearly the same bed. Walls that slid leave a bed that depends chaotically on every
detail of the release (another step is another sample), so their F_max are compared as ensembles: mean and standard
deviation over the slid masses at each v0, the difference of the means with its standard error (Welch), against the
bed-to-bed spread of F_max (+-16.6 N at 10 m/s, docs/calibration.md).
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

V0S = [10 / math.sqrt(8), 10 / math.sqrt(4), 10 / math.sqrt(2), 10.0]
HELD_M = 1e-3  # a wall that moved at most this far in its release held [m]


def nearest_v0(v_impact):
    """The Table I v0 of an impact speed (v_impact is v0 plus the fall from h0 to the surface: 3.8, 5.2, 7.2, 10.1)."""
    return min(V0S, key=lambda v: abs(math.sqrt(v * v + 2 * 9.8 * 0.1) - v_impact))


def load(path, need_release=False):
    rows = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            if r.get("sweep", "table1") != "table1" or r.get("status", "done") != "done":
                continue
            try:
                key = (float(r["wall_mass_kg"]), round(nearest_v0(float(r["v_impact_mps"])), 4))
                rows[key] = {k: float(v) for k, v in r.items() if k in ("F_max_N", "W_star_N", "dx_release_m") and v}
            except (KeyError, ValueError):
                sys.exit(f"error: {path}: a table1 row without wall_mass_kg, v_impact_mps or F_max_N")
            if need_release and "dx_release_m" not in rows[key]:
                sys.exit(f"error: {path}: no dx_release_m for M_w = {key[0]} kg (the release's release.json)")
    if not rows:
        sys.exit(f"error: {path}: no finished table1 rows")
    return rows


def mean_sd(xs):
    m = sum(xs) / len(xs)
    return m, (math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else float("nan"))


def plot(png, common, ref, new, label):
    """F_max against M_w at each v0, both steps (gnuplot, as scripts/report.py draws its figures)."""
    v0s = sorted({k[1] for k in common})
    with tempfile.TemporaryDirectory() as d:
        for i, v0 in enumerate(v0s):
            with open(os.path.join(d, f"v{i}.dat"), "w") as f:
                for k in sorted(k for k in common if k[1] == v0):
                    f.write(f"{k[0]} {ref[k]['F_max_N']} {new[k]['F_max_N']}\n")
        lines = [f"set terminal pngcairo size 900,600; set output '{png}'", "set logscale x; set xrange [0.2:4]",
                 "set xlabel 'M_w [kg]'; set ylabel 'F_{base}^{max} [N]'", "set key bottom right font ',9'",
                 "plot " + ", ".join(
                     f"'{d}/v{i}.dat' u 1:2 w p pt 6 lc {i + 1} t 'v0 = {v0:.3g} m/s, releases at t_c/50', "
                     f"'{d}/v{i}.dat' u 1:3 w p pt 2 lc {i + 1} t 'releases at {label}'" for i, v0 in enumerate(v0s))]
        subprocess.run(["gnuplot"], input="\n".join(lines) + "\n", text=True, check=True)
    print(f"wrote {png}")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results")
    ap.add_argument("--reference", default=os.path.join(here, "..", "docs", "data", "table1-release-dt50.csv"))
    ap.add_argument("--out", help="a figure of F_max against M_w, both steps")
    ap.add_argument("--label", default="the other step", help="the sweep's step in the figure's key, e.g. t_c/10")
    a = ap.parse_args()
    new, ref = load(a.results, need_release=True), load(a.reference)
    common = sorted(set(new) & set(ref))
    if not common:
        sys.exit("error: no (M_w, v0) in both tables")
    print("| v0 [m/s] | held walls: n, largest |dF_max| | slid walls: n, F_max t_c/50 (mean +- sd) | "
          "F_max other step | difference of means +- s.e. |")
    print("|---|---|---|---|---|")
    for v0 in sorted({k[1] for k in common}):
        keys = [k for k in common if k[1] == v0]
        held = [k for k in keys if new[k]["dx_release_m"] <= HELD_M]
        slid = [k for k in keys if k not in held]
        dheld = max((abs(new[k]["F_max_N"] / ref[k]["F_max_N"] - 1) for k in held), default=float("nan"))
        line = f"| {v0:.3g} | {len(held)}, {100 * dheld:.2f} % |"
        if len(slid) >= 2:
            (mr, sr), (mn, sn) = mean_sd([ref[k]["F_max_N"] for k in slid]), mean_sd([new[k]["F_max_N"] for k in slid])
            se = math.sqrt(sr * sr / len(slid) + sn * sn / len(slid))
            line += f" {len(slid)}, {mr:.1f} +- {sr:.1f} N | {mn:.1f} +- {sn:.1f} N | {mn - mr:+.1f} +- {se:.1f} N |"
        else:
            line += " - | - | - |"
        print(line)
    if a.out:
        plot(a.out, common, ref, new, a.label)
    return 0


if __name__ == "__main__":
    sys.exit(main())
