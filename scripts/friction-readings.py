#!/usr/bin/env python3
"""Readings of the movable wall's friction side by side: for each, the releases against the paper's Eq. 9 and what
F_max(M_w) then does.

  /usr/bin/python3 scripts/friction-readings.py LABEL=SWEEP_DIR [LABEL=SWEEP_DIR ...] [--v0 10] --out DIR
  (the last "=" ends the label, so a label may hold one: "s = 3=ensemble-s3")

Each SWEEP_DIR is an `ensemble` sweep of drivers/sweep.py made with one reading (e.g. the default, one with
--wall-static-ratio S, one with --eta E). Per reading and mass:
- the slide at release, mean and sd over the fills, beside Eq. 9 with the paper's fit, and whether they agree
  (within a factor of 2, or both below 10 um: scripts/reportlib/releases.py);
- F_max at --v0: the mean over all runs, its standard error from the release means (the points of one release share
  its bed), and each run paired with the heaviest wall's run on the same fill and point (scripts/reportlib/ensemble.py,
  the report's own statistics); per reading, the blocked regression of the release means on M_w.
Writes DIR/readings.csv, DIR/readings.md (printed too) and DIR/readings.png (slide and F_max against M_w).
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)  # reportlib
sys.path.insert(1, os.path.join(os.path.dirname(HERE), "analysis", "python"))  # its readers: dpmimpact
from reportlib.common import isfin  # noqa: E402
from reportlib.ensemble import EnsembleAnalysis  # noqa: E402
from reportlib.inputs import InputError, read_results  # noqa: E402
from reportlib.releases import FLOOR, agrees, eq9, per_mass, releases, write_table  # noqa: E402


def reading(label, sweep, v0):
    """The per-mass rows of one reading, and its blocked regression (None when not evaluated)."""
    slides = per_mass(releases(sweep))
    path = os.path.join(sweep, "results.csv")
    try:
        runs = [r for r in read_results(path) if r["sweep"] == "ensemble" and r["status"] == "done"
                and isfin(r["v0_mps"]) and abs(r["v0_mps"] - v0) <= 1e-9 * v0]
    except (InputError, OSError) as e:
        raise SystemExit(f"error: {path}: {e}") from None
    if not runs:
        raise SystemExit(f"error: {path} has no finished ensemble run at v0 = {v0:g} m/s")
    stats = EnsembleAnalysis()._ensemble_v0(v0, runs)
    by_mass = {round(m["wall_mass_kg"], 6): m for m in stats["masses"]}
    rows = []
    for m, (dx, dx_sd) in slides.items():
        f = by_mass.get(round(m, 6))
        pr = f["paired"] if f else {}
        rows.append(dict(reading=label, wall_mass_kg=m, dx_release_m=dx, dx_release_sd_m=dx_sd, dx_eq9_m=eq9(m),
                         agrees_eq9=agrees(dx, m), F_max_N=f["mean_N"] if f else float("nan"),
                         F_max_se_N=f["se_N"] if f else float("nan"), n_runs=f["n_runs"] if f else 0,
                         paired_diff_N=pr.get("diff_N", float("nan")), paired_diff_se_N=pr.get("diff_se_N", float("nan")),
                         pairs=pr.get("pairs", 0), pairs_negative=pr.get("negative", 0)))
    return rows, stats["regression"]


def fmt(x, spec):
    return format(x, spec) if isfin(x) else "-"


def table(results, v0):
    md = []
    for label, (rows, reg) in results.items():
        ok = sum(r["agrees_eq9"] for r in rows)
        trend = ("slope %s ± %s N/kg, p = %s" % (fmt(reg["slope_N_per_kg"], ".3g"), fmt(reg["slope_se_N_per_kg"], ".2g"),
                                                 fmt(reg["p_two_sided"], ".2g")) if reg else "not evaluated")
        md += [f"**{label}**: {ok} of {len(rows)} masses agree with Eq. 9; F_max at {v0:g} m/s against M_w, blocked "
               f"regression of the release means: {trend}", "",
               "| M_w [kg] | slide [m] | Eq. 9 [m] | agrees | F_max [N] | s.e. [N] | paired with the heaviest [N] | "
               "pairs < 0 |", "|---|---|---|---|---|---|---|---|"]
        for r in rows:
            sd = "" if not isfin(r["dx_release_sd_m"]) else " ± " + fmt(r["dx_release_sd_m"], ".2g")
            md.append(f"| {r['wall_mass_kg']:g} | {fmt(r['dx_release_m'], '.3g')}{sd} | {r['dx_eq9_m']:.3g} | "
                      f"{'yes' if r['agrees_eq9'] else 'no'} | {fmt(r['F_max_N'], '.1f')} | {fmt(r['F_max_se_N'], '.2g')} | "
                      f"{fmt(r['paired_diff_N'], '+.2f')} ± {fmt(r['paired_diff_se_N'], '.2g')} | "
                      f"{r['pairs_negative']} of {r['pairs']} |")
        md.append("")
    md.append(f"(slides: mean ± sd over the fills; agrees: within a factor of 2 of Eq. 9, or both below {FLOOR:g} m; "
              "F_max: mean over the runs, s.e. from the release means; paired: the mean difference to the heaviest "
              "wall on the same fill and point ± the s.e. of its per-fill means)")
    return "\n".join(md) + "\n"


def figure(results, v0, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    ms = sorted({r["wall_mass_kg"] for rows, _ in results.values() for r in rows})
    grid = [ms[0] + (ms[-1] - ms[0]) * i / 200 for i in range(201)]
    a.plot(grid, [eq9(m) for m in grid], "k-", lw=1, label="Eq. 9 (the paper's fit)")
    a.axhline(FLOOR, color="0.6", ls=":", lw=1)
    for k, (label, (rows, _)) in enumerate(results.items()):
        c = "C%d" % k
        pts = [(r["wall_mass_kg"], max(r["dx_release_m"], 0.3 * FLOOR)) for r in rows]  # held walls drawn below the floor
        a.plot(*zip(*pts), "o-", color=c, ms=4, label=label)
        f = [(r["wall_mass_kg"], r["F_max_N"], r["F_max_se_N"]) for r in rows if isfin(r["F_max_N"])]
        b.errorbar([x for x, _, _ in f], [y for _, y, _ in f], yerr=[e if isfin(e) else 0 for _, _, e in f], fmt="o-",
                   color=c, ms=4, capsize=3, label=label)
    a.set_yscale("log")
    a.set_ylim(0.1 * FLOOR, 1)
    a.set_xlabel("M_w [kg]")
    a.set_ylabel("slide at release [m] (held walls at the bottom)")
    a.legend(fontsize=8)
    b.set_xlabel("M_w [kg]")
    b.set_ylabel(f"F_max at {v0:g} m/s [N] (mean ± s.e.)")
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("readings", nargs="+", metavar="LABEL=SWEEP_DIR")
    ap.add_argument("--v0", type=float, default=10.0, help="impact speed of the F_max columns [m/s]")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    results = {}
    for spec in a.readings:
        label, sep, sweep = spec.rpartition("=")  # a label may hold "=" (s = 3), a folder not
        if not sep or not label or not sweep:
            raise SystemExit(f"error: '{spec}' is not LABEL=SWEEP_DIR")
        results[label] = reading(label, sweep, a.v0)
    text = table(results, a.v0)
    print(text, end="")
    write_table(a.out, "readings", [r for rr, _ in results.values() for r in rr], text)
    figure(results, a.v0, os.path.join(a.out, "readings.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
