#!/usr/bin/env python3
"""F_base(t) of one impact run and, given a sweep, F_max against M_w: PNG figures from the files the programs write.

Usage: python3 analysis/python/examples/plot_impact.py RUN_DIR [--sweep SWEEP_DIR] [--out DIR]

RUN_DIR holds impact.log and summary.json (build/impact --out RUN_DIR). Writes DIR/force_vs_time.png: F_base(t)
against the time since first contact [ms], the peak marked. With --sweep (drivers/sweep.py's --out folder, its
results.csv), also DIR/fmax_vs_mass.png: F_max against M_w, one series per v0, of the runs that are done (those
of the table1 sweep when it has any).
DIR defaults to RUN_DIR.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), ".."))
import dpmimpact as dpm  # noqa: E402


def plot_force(run_dir, png):
    log, s = dpm.read_log(os.path.join(run_dir, "impact.log")), dpm.read_summary(run_dir)
    t_contact = s.get("t_contact_s", 0.0)
    p = dpm.peak(log)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(1e3 * (log["time"] - t_contact), log["F_base"], lw=0.8, color="#1f4fd8", label="F_base (impact.log)")
    ax.plot([1e3 * (p.time - t_contact)], [p.value], "o", color="#d62728", label="peak %.1f N" % p.value)
    ax.axhline(s["W_star_N"], ls="--", lw=0.8, color="grey", label="W* %.2f N" % s["W_star_N"])
    ax.set_xlabel("t - t_contact [ms]")
    ax.set_ylabel("F_base [N]")
    ax.set_title("M_w = %g kg, v0 = %g m/s" % (s.get("wall_mass_kg", float("nan")), s.get("input_v0", float("nan"))))
    ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)


def plot_fmax(sweep_dir, png):
    r = dpm.read_results(sweep_dir)
    done = r[(r["status"] == "done") & r["F_max_N"].notna() & r["wall_mass_kg"].notna()]
    if (done["sweep"] == "table1").any():  # the mass sweep; the others vary v0, r_p or k at one mass
        done = done[done["sweep"] == "table1"]
    if done.empty:
        raise ValueError("%s: no run that is done" % os.path.join(sweep_dir, "results.csv"))
    fig, ax = plt.subplots(figsize=(6, 4))
    for v0, g in done.groupby(done["v0_mps"].round(4)):
        g = g.sort_values("wall_mass_kg")
        ax.plot(g["wall_mass_kg"], g["F_max_N"], "o-", ms=4, label="v0 = %.3g m/s" % v0)
    ax.set_xscale("log")
    ax.set_xlabel("M_w [kg]")
    ax.set_ylabel("F_max [N]")
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir", metavar="RUN_DIR", help="an impact's output folder (impact.log, summary.json)")
    ap.add_argument("--sweep", help="a sweep's output folder (results.csv): also F_max against M_w")
    ap.add_argument("--out", help="folder of the PNG files (default: RUN_DIR)")
    a = ap.parse_args(argv)
    out = a.out or a.run_dir
    os.makedirs(out, exist_ok=True)
    try:
        plot_force(a.run_dir, os.path.join(out, "force_vs_time.png"))
        print("wrote", os.path.join(out, "force_vs_time.png"))
        if a.sweep:
            plot_fmax(a.sweep, os.path.join(out, "fmax_vs_mass.png"))
            print("wrote", os.path.join(out, "fmax_vs_mass.png"))
    except (ValueError, KeyError) as e:
        print("error: %s" % (e.args[0] if isinstance(e, ValueError) else "summary.json has no key %s" % e),
              file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
