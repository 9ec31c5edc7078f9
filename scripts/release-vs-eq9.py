#!/usr/bin/env python3
"""The releases of a sweep against the paper's Eq. 9: how far each movable wall slides, and why.

  scripts/release-vs-eq9.py SWEEP_DIR [--out DIR]

For every release under SWEEP_DIR/releases (drivers/sweep.py's layout: releases/<bed>-<M_w>/release.json and
release-wall.log) it reads the slide (release.json dx_final_m: the container's width change, Eq. 10) and the push
of the grains on the wall once it rests again (F_wall_N), beside the wall's friction threshold mu* M_w g =
eta M_w^2 g (SCENE's Coulomb stick-slip). The grains' push on the wall at rest before the release, F_rest, is the
first F_push of release-wall.log of the bed's releases whose wall did not move (the same bed pushes every wall
alike; a wall that moves sheds most of it within its first micrometres, before the log's first row). A wall can
only start sliding where F_rest > eta M_w^2 g, that is below M_c = sqrt(F_rest / (eta g)). Eq. 9 with the paper's
fit (Delta x_0 = 29.8 m, zeta = 102.3, eta = 0.21 1/kg) gives the slide of the paper's walls.

Writes DIR/releases.csv (one row per release) and DIR/releases.md (per mass: mean and standard deviation over the
beds) and prints the table.
"""
import argparse
import csv
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # reportlib: the paper's constants and laws
from reportlib import laws  # noqa: E402
from reportlib.constants import ETA, PAPER  # noqa: E402

G = 9.8  # m/s^2


def eq9(mass):
    """The paper's Eq. 9 with its fit (Delta x_0 = 29.8 m, zeta = 102.3) [m]."""
    return laws.eq9(mass, PAPER["dx0"], PAPER["zeta"])


def first_push(log):
    """F_push [N] of the first data row of a release-wall.log (time dx_wall v_wall F_push sliding)."""
    with open(log) as f:
        for line in f:
            parts = line.split()
            if not parts or line.startswith("#") or parts[0] == "time":
                continue
            return float(parts[3])
    raise ValueError(f"{log}: no data row")


def releases(sweep):
    root = os.path.join(sweep, "releases")
    if not os.path.isdir(root):
        raise SystemExit(f"error: '{sweep}' has no releases folder (drivers/sweep.py --out DIR)")
    rows = []
    for name in sorted(os.listdir(root)):
        d = os.path.join(root, name)
        rec = os.path.join(d, "release.json")
        if not os.path.isfile(rec):
            continue  # not finished
        j = json.load(open(rec))
        m = float(j["input_wall-mass"])
        push = first_push(os.path.join(d, "release-wall.log"))
        rows.append(dict(bed=name.rsplit("-", 1)[0], wall_mass_kg=m, F_push_first_row_N=push,
                         threshold_N=ETA * m * m * G, dx_release_m=j["dx_final_m"],
                         F_wall_rest_N=j["F_wall_N"], F_base_rest_N=j["F_base_N"], dx_eq9_m=eq9(m),
                         time_step_factor=j.get("input_time-step-factor", "")))
    if not rows:
        raise SystemExit(f"error: '{root}' holds no finished release (release.json)")
    for bed in {r["bed"] for r in rows}:
        still = [r["F_push_first_row_N"] for r in rows if r["bed"] == bed and r["dx_release_m"] == 0]
        rest = statistics.fmean(still) if still else float("nan")
        for r in rows:
            if r["bed"] == bed:
                r["F_rest_N"], r["M_c_kg"] = rest, math.sqrt(rest / (ETA * G))
    return rows


def mean_sd(values):
    """(mean, sd) of the finite values; NaN where there are none (sd: fewer than two)."""
    v = [x for x in values if math.isfinite(x)]
    return (statistics.fmean(v) if v else float("nan")), (statistics.stdev(v) if len(v) > 1 else float("nan"))


def pm(v, fmt):
    """'mean ± sd', or the mean alone for one bed."""
    return format(v[0], fmt) + ("" if math.isnan(v[1]) else " ± " + format(v[1], fmt))


def table(rows):
    beds = sorted({r["bed"] for r in rows})
    rest = [next(r["F_rest_N"] for r in rows if r["bed"] == b) for b in beds]
    head = "F_rest (the push at rest before release) per bed: " + ", ".join(
        f"{b} {f:.3f} N (M_c = {math.sqrt(f / (ETA * G)):.3f} kg)" for b, f in zip(beds, rest)) + "\n\n"
    lines = ["| M_w [kg] | beds | eta M_w^2 g [N] | F_rest / eta M_w^2 g | slide [m] | Eq. 9 [m] | "
             "slide / Eq. 9 | F_wall at rest after [N] |",
             "|---|---|---|---|---|---|---|---|"]
    for m in sorted({r["wall_mass_kg"] for r in rows}, reverse=True):
        rs = [r for r in rows if r["wall_mass_kg"] == m]
        rest, dx, fw = (mean_sd([r[k] for r in rs]) for k in ("F_rest_N", "dx_release_m", "F_wall_rest_N"))
        lines.append(f"| {m:g} | {len(rs)} | {ETA * m * m * G:.3f} | {rest[0] / (ETA * m * m * G):.3g} | "
                     f"{pm(dx, '.3g')} | {eq9(m):.3g} | {dx[0] / eq9(m):.3g} | {pm(fw, '.3f')} |")
    return head + "\n".join(lines) + "\n\n(mean ± standard deviation over the beds)\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep")
    ap.add_argument("--out", default=None, help="folder for releases.csv and releases.md (default: print only)")
    a = ap.parse_args()
    rows = releases(a.sweep)
    text = table(rows)
    print(text, end="")
    if a.out:
        os.makedirs(a.out, exist_ok=True)
        with open(os.path.join(a.out, "releases.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        with open(os.path.join(a.out, "releases.md"), "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
