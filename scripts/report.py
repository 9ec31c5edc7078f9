#!/usr/bin/env python3
"""Figures and report of the paper reproduction: the paper's figures and our fits beside its values.

Usage: python3 scripts/report.py SWEEP_OUT --out REPORT_DIR [--analyse PATH] [--title TEXT] [--preamble FILE]
                                 [--masses CSV] [--gnuplot PATH] [--monotonic-tol N] [--max-log-points N]
                                 [--dx total|impact]

Reads SWEEP_OUT/results.csv (one row per run: sweep,run,status,fill_seed,offset_y_m,wall_mass_kg,v0_mps,h0_m,
projectile_radius_m,stiffness_Npm,v_impact_mps,W_star_N,F_max_N,t_peak_s,t_contact_s,dx_max_m,dx_release_m,...,dir)
and, per run directory, impact.log, summary.json and (optionally, one run) impact.data, all with the readers of
analysis/python/dpmimpact (docs/python.md). Fits the paper's laws with the project's
`analyse` CLI (Eqs. 7, 9, 11, 17; beta from Eq. 16), renders PNGs with gnuplot (pngcairo) that match the paper's
Figs. 4 and 6-13 plus Delta x(M_w) with Eq. 9, and writes REPORT_DIR/report.md (figures, our values beside the
paper's, the trend checks as PASS/FAIL) and REPORT_DIR/summary.json (every fitted number).

Sweeps: table1 (Table I masses x four v0: Figs. 6, 7, 8, 10, 13, Delta x), fig9 (M_w = 3.49 kg, v from near 0 to
15 m/s: Fig. 9, Eq. 7), fig11 (the same with k = 1.2e6 N/m: Fig. 11), fig12 (r_p = 5-40 mm: Fig. 12, the alpha(r_p)
check), and, when results.csv has its rows, ensemble (masses x fills x impact points x v0: the mean F_max(M_w) with
its standard error, the trend's significance and size against the bed-to-bed scatter, REPORT_DIR/ensemble.csv). A
missing paper sweep leaves its figures out with a note; a failed fit is reported with analyse's message.
Python 3 with numpy and pandas (the dpmimpact readers; Debian: /usr/bin/python3 with python3-numpy python3-pandas);
gnuplot 5.4.
"""
import argparse
import os
import shutil
import sys
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
# the dpmimpact readers (analysis/python/dpmimpact)
sys.path.insert(1, os.path.join(os.path.dirname(os.path.dirname(os.path.realpath(__file__))), "analysis", "python"))

from reportlib.constants import REPO  # noqa: E402
from reportlib.generator import Report  # noqa: E402
from reportlib.inputs import InputError, require_dpmimpact  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep_out", metavar="SWEEP_OUT", help="the sweep runner's output directory (results.csv)")
    ap.add_argument("--out", required=True, help="report directory (created; figures, report.md, summary.json)")
    ap.add_argument("--analyse", default=str(REPO / "build" / "analyse"),
                    help="the analyse CLI (default: build/analyse of the repository)")
    ap.add_argument("--title", default=None, help="title of report.md")
    ap.add_argument("--preamble", default=None, help="Markdown file inserted after the title (e.g. the calibration's "
                                                     "explanation of the force scale)")
    ap.add_argument("--masses", default=None, help="Table I CSV (default: data/table1-masses.csv)")
    ap.add_argument("--gnuplot", default="gnuplot", help="gnuplot executable")
    ap.add_argument("--monotonic-tol", type=float, default=0.0,
                    help="F_max increase [N] tolerated between adjacent masses before it counts as a violation")
    ap.add_argument("--max-log-points", type=int, default=1500, help="points per F_base(t) curve in Figs. 6-7")
    ap.add_argument("--dx", choices=["total", "impact"], default="total",
                    help="Delta x of Eqs. 9-11: the wall's displacement from X0 at the impact, its slide in the "
                         "release plus its largest displacement during the impact (default; the container's width "
                         "of Eq. 10), or the impact's displacement alone (impact)")
    args = ap.parse_args(argv)
    if shutil.which(args.gnuplot) is None and not os.path.isfile(args.gnuplot):
        print("error: gnuplot not found: %s" % args.gnuplot, file=sys.stderr)
        return 2
    args.analyse = str(Path(args.analyse).resolve()) if args.analyse else None
    try:
        require_dpmimpact()
        Report(args).generate()
    except InputError as e:
        print("error: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
