#!/usr/bin/env python3
"""The releases of a sweep against the paper's Eq. 9: how far each movable wall slides, and why.

  scripts/release-vs-eq9.py SWEEP_DIR [SWEEP_DIR ...] [--out DIR] [--floor 1e-5] [--at T]

For every release under SWEEP_DIR/releases (drivers/sweep.py's layout: releases/<bed>-<M_w>/release.json and
release-wall.log) it reads the slide (release.json dx_final_m: the container's width change, Eq. 10) and the push
of the grains on the wall once it rests again (F_wall_N), beside the wall's friction threshold mu* M_w g =
eta M_w^2 g (SCENE's Coulomb stick-slip), times the static-to-kinetic ratio s the wall was released with
(release --wall-static-ratio; 1 is the scene's reading), with the eta the release was given (release --eta; the
scene's 0.21 1/kg otherwise). Eq. 9 is always the paper's, for its eta = 0.21 1/kg. The grains' push on the wall at rest before the release, F_rest, is the
first F_push of release-wall.log of the bed's releases whose wall did not move (the same bed pushes every wall
alike; a wall that moves sheds most of it within its first micrometres, before the log's first row). A wall can
only start sliding where F_rest > s eta M_w^2 g, that is below M_c = sqrt(F_rest / (s eta g)). Eq. 9 with the
paper's fit (Delta x_0 = 29.8 m, zeta = 102.3, eta = 0.21 1/kg) gives the slide of the paper's walls.

A mass agrees with Eq. 9 when its mean slide is within a factor of 2 of Eq. 9's, or when both are below --floor
(default 10 um, 1/200 of the smallest grain radius: Eq. 9 never gives 0, and a wall that holds slides exactly 0).
Several sweep folders (one per reading, e.g. one per --wall-static-ratio) give one table each and a summary line
per reading: how many masses agree.

--at T takes each wall's displacement T seconds after the release instead of its final slide: the reading where the
paper's impacts started before the walls came to rest.

Writes DIR/releases.csv (one row per release) and DIR/releases.md (per reading and mass: mean and standard
deviation over the beds) and prints the tables.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # reportlib: the paper's constants and laws
from reportlib.releases import FLOOR, agrees, eq9, mean_sd, releases, write_table  # noqa: E402


def pm(v, fmt):
    """'mean ± sd', or the mean alone for one bed."""
    return format(v[0], fmt) + ("" if math.isnan(v[1]) else " ± " + format(v[1], fmt))


def table(rows, floor):
    """One table per reading (sweep folder): per mass the mean and sd over the beds; and its summary line."""
    out = []
    for sweep in dict.fromkeys(r["sweep"] for r in rows):  # in the order given
        rr = [r for r in rows if r["sweep"] == sweep]
        ratio = sorted({r["static_ratio"] for r in rr})
        etas = sorted({r["eta"] for r in rr})
        beds = sorted({r["bed"] for r in rr})
        rest = [next((r["F_rest_N"], r["M_c_kg"]) for r in rr if r["bed"] == b) for b in beds]
        head = (f"{sweep}: eta = {', '.join(f'{x:g}' for x in etas)} 1/kg, static/kinetic ratio s = "
                f"{', '.join(f'{x:g}' for x in ratio)}\n"
                "F_rest (the push at rest before release) per bed: " + ", ".join(
                    f"{b} {f:.3f} N (M_c = {mc:.3f} kg)" for b, (f, mc) in zip(beds, rest)) + "\n\n")
        lines = ["| M_w [kg] | beds | eta M_w^2 g [N] | F_rest / (s eta M_w^2 g) | slide [m] | Eq. 9 [m] | "
                 "slide / Eq. 9 | agrees | F_wall at rest after [N] |",
                 "|---|---|---|---|---|---|---|---|---|"]
        n_ok = 0
        masses = sorted({r["wall_mass_kg"] for r in rr}, reverse=True)
        for m in masses:
            rs = [r for r in rr if r["wall_mass_kg"] == m]
            rest, dx, fw = (mean_sd([r[k] for r in rs]) for k in ("F_rest_N", "dx_release_m", "F_wall_rest_N"))
            ok = agrees(dx[0], m, floor)
            n_ok += ok
            kinetic = rs[0]["threshold_N"]
            lines.append(f"| {m:g} | {len(rs)} | {kinetic:.3f} | "
                         f"{rest[0] / (rs[0]['static_ratio'] * kinetic):.3g} | {pm(dx, '.3g')} | "
                         f"{eq9(m):.3g} | {dx[0] / eq9(m):.3g} | {'yes' if ok else 'no'} | {pm(fw, '.3f')} |")
        out.append(head + "\n".join(lines) + "\n\n(mean ± standard deviation over the beds)\n\n"
                   f"{sweep}: {n_ok} of {len(masses)} masses agree with Eq. 9 (a factor of 2, or both below "
                   f"{floor:g} m)\n")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweeps", nargs="+", metavar="SWEEP_DIR")
    ap.add_argument("--out", default=None, help="folder for releases.csv and releases.md (default: print only)")
    ap.add_argument("--floor", type=float, default=FLOOR, help="slides below this agree with Eq. 9's below it [m]")
    ap.add_argument("--at", type=float, default=None, help="the slide T seconds after the release, not the final one")
    a = ap.parse_args()
    if not a.floor >= 0:
        raise SystemExit(f"error: --floor {a.floor:g} m is out of range; allowed: >= 0")
    if a.at is not None and not a.at >= 0:
        raise SystemExit(f"error: --at {a.at:g} s is out of range; allowed: >= 0")
    rows = [r for sweep in a.sweeps for r in releases(sweep, a.at)]
    text = table(rows, a.floor)
    print(text, end="")
    if a.out:
        write_table(a.out, "releases", rows, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
