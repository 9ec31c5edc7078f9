#!/usr/bin/env python3
"""Figures and report of the paper reproduction: the paper's figures and our fits beside its values.

Usage: python3 scripts/report.py SWEEP_OUT --out REPORT_DIR [--analyse PATH] [--title TEXT] [--preamble FILE]
                                 [--masses CSV] [--gnuplot PATH] [--monotonic-tol N] [--max-log-points N]

Reads SWEEP_OUT/results.csv (one row per run: sweep,run,status,wall_mass_kg,v0_mps,h0_m,projectile_radius_m,
stiffness_Npm,v_impact_mps,W_star_N,F_max_N,t_peak_s,dx_max_m,max_overlap_ratio,energy_error,wall_s,dir) and, per run
directory, impact.log, summary.json and (optionally, one run) impact.data. Fits the paper's laws with the project's
`analyse` CLI (Eqs. 7, 9, 11, 17; beta from Eq. 16), renders PNGs with gnuplot (pngcairo) that match the paper's
Figs. 4 and 6-13 plus Delta x(M_w) with Eq. 9, and writes REPORT_DIR/report.md (figures, our values beside the
paper's, the trend checks as PASS/FAIL) and REPORT_DIR/summary.json (every fitted number).

Sweeps: table1 (Table I masses x four v0: Figs. 6, 7, 8, 10, 13, Delta x), fig9 (M_w = 3.49 kg, v from near 0 to
15 m/s: Fig. 9, Eq. 7), fig11 (the same with k = 1.2e6 N/m: Fig. 11), fig12 (r_p = 5-40 mm: Fig. 12, the alpha(r_p)
check). A missing sweep leaves its figures out with a note; a failed fit is reported with analyse's message.
Python 3 standard library only; gnuplot 5.4.
"""
import argparse
import bisect
import datetime
import json
import math
import os
import shutil
import sys
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from reportlib.analyse import Analyse, Fit, write_csv  # noqa: E402
from reportlib.common import fm, fmt, fnum, isfin, log, logspace, pm, rel, same_mass, v0_key, v0_label  # noqa: E402
from reportlib.constants import (ALPHA_P_MIN, ETA, PAPER, REPO, SERIES, SLID_M, STATIC_MASS,  # noqa: E402
                                 SWEEPS)
from reportlib.inputs import (InputError, contact_time, index_xballs, read_log, read_masses,  # noqa: E402
                              read_results, read_summary, read_xballs_frame)
from reportlib.laws import eq7, janssen_constant, janssen_dynamic  # noqa: E402
from reportlib.plotting import Figure, Plotter, decimate, gp_palette, gp_str, rainbow  # noqa: E402
from reportlib.stats import chi2_survival, kendall, mean_sd  # noqa: E402





# ---------------------------------------------------------------------------------------------------------------------
# the report

class Report:
    def __init__(self, args):
        self.args = args
        self.sweep_out = Path(args.sweep_out).resolve()
        self.out = Path(args.out).resolve()
        self.notes, self.figures, self.fits = [], [], {}
        self.checks = {}
        self.reference = {}

    # ---- loading ----
    def load(self):
        res = self.sweep_out / "results.csv"
        if not res.exists():
            raise InputError("no results table: %s" % res)
        self.all_runs = read_results(res)
        log("read %d rows from %s" % (len(self.all_runs), res))
        self.failed = [r for r in self.all_runs if r["status"] != "done"]
        done = [r for r in self.all_runs if r["status"] == "done"]
        # a run listed twice (re-run after a failure, or a duplicate): the last done row counts
        seen, self.duplicates = {}, 0
        for r in done:
            key = (r["sweep"], fmt(r["wall_mass_kg"], 6), fmt(r["v0_mps"], 6), fmt(r["projectile_radius_m"], 6),
                   fmt(r["stiffness_Npm"], 6), r["run"])
            if key in seen:
                self.duplicates += 1
            seen[key] = r
        self.runs = list(seen.values())
        unknown = sorted({r["sweep"] for r in self.runs} - set(SWEEPS))
        if unknown:
            self.notes.append("Rows of unknown sweeps were ignored: %s." % ", ".join(unknown))
        if self.duplicates:
            self.notes.append("%d duplicate done rows: the last one of each counts." % self.duplicates)
        self.sweep = {s: [r for r in self.runs if r["sweep"] == s and isfin(r["F_max_N"])] for s in SWEEPS}
        for s in SWEEPS:
            nofmax = [r for r in self.runs if r["sweep"] == s and not isfin(r["F_max_N"])]
            if nofmax:
                self.notes.append("%s: %d done rows without F_max_N were ignored." % (s, len(nofmax)))
        masses_csv = self.args.masses or str(REPO / "data" / "table1-masses.csv")
        self.masses, self.masses_source = read_masses(masses_csv, self.runs)
        self.mass_rank = {}
        for i, m in enumerate(self.masses):
            self.mass_rank[m] = i / max(1, len(self.masses) - 1)
        for s in SWEEPS:
            d = len(self.sweep[s])
            f = len([r for r in self.failed if r["sweep"] == s])
            log("sweep %-6s: %d done, %d not done" % (s, d, f))
            if d == 0:
                self.notes.append("Sweep %s is absent from results.csv (or has no done run): its figures are left "
                                  "out." % s)

    def rank(self, m):
        """0 for the largest Table I mass, 1 for the lightest (the colour scale of Figs. 7, 8, 13)."""
        for mm, f in self.mass_rank.items():
            if same_mass(mm, m):
                return f
        if len(self.masses) > 1 and isfin(m) and m > 0:
            lo, hi = math.log(min(self.masses)), math.log(max(self.masses))
            return min(1.0, max(0.0, (hi - math.log(m)) / (hi - lo))) if hi > lo else 0.0
        return 0.0

    def run_dir(self, r):
        return self.sweep_out / r["dir"]

    def speed(self, r):
        return r["v_impact_mps"] if isfin(r["v_impact_mps"]) else float("nan")

    def table1_by_v0(self):
        groups = {}
        for r in self.sweep["table1"]:
            groups.setdefault(v0_key(r["v0_mps"]), []).append(r)
        for k in groups:
            groups[k].sort(key=lambda r: -r["wall_mass_kg"])
        return dict(sorted(groups.items(), key=lambda kv: -kv[0]))

    def reference_run(self):
        """The paper's Fig. 6 case: M_w = 3.4914 kg, v0 = 10 m/s (table1 first, then any sweep with k = 1.2e5)."""
        for s in ("table1", "fig9", "fig12"):
            for r in self.sweep[s]:
                if same_mass(r["wall_mass_kg"], STATIC_MASS) and v0_key(r["v0_mps"]) == 10.0 and \
                        (not isfin(r["projectile_radius_m"]) or abs(r["projectile_radius_m"] - 0.005) < 1e-6):
                    return r
        return None

    # ---- fits ----
    def fit_all(self):
        fdir = self.out / "fits"
        fdir.mkdir(exist_ok=True)
        an = Analyse(self.args.analyse, fdir)
        if not an.available:
            self.notes.append("The analyse binary %s was not found: every fit is reported as failed." % an.path)
        self.analyse = an

        # Eq. 7, soft grains (Fig. 9)
        f = self.fits["eq7_soft"] = Fit("eq7_soft", "Eq. 7, k = 1.2e5 N/m (Fig. 9)")
        pts = [(self.speed(r), r["F_max_N"]) for r in self.sweep["fig9"] if isfin(self.speed(r))]
        if len(pts) < 4:
            static = [r for r in self.sweep["table1"] if same_mass(r["wall_mass_kg"], STATIC_MASS)]
            alt = [(self.speed(r), r["F_max_N"]) for r in static if isfin(self.speed(r))]
            if len(alt) >= 3:
                f.note = ("fig9 has %d usable points: fitted instead to the table1 runs at M_w = %g kg (%d speeds)"
                          % (len(pts), STATIC_MASS, len(alt)))
                pts = alt
        self._fit_eq7(an, f, pts, "eq7_soft")

        f = self.fits["eq7_stiff"] = Fit("eq7_stiff", "Eq. 7, k = 1.2e6 N/m (Fig. 11)")
        self._fit_eq7(an, f, [(self.speed(r), r["F_max_N"]) for r in self.sweep["fig11"] if isfin(self.speed(r))],
                      "eq7_stiff", ["--stiff"])

        # Eq. 9 on the reference velocity of table1
        f = self.fits["eq9"] = Fit("eq9", "Eq. 9, Delta x(M_w)")
        groups = self.table1_by_v0()
        self.eq9_v0 = 10.0 if 10.0 in groups else (max(groups) if groups else None)
        dx = self.dx_key()
        rows = [(r["wall_mass_kg"], r[dx]) for r in groups.get(self.eq9_v0, []) if isfin(r[dx])]
        if len(rows) >= 3:
            write_csv(fdir / "eq9.csv", ["wall_mass_kg", dx], rows)
            log("fit Eq. 9 (%d points, v0 = %s m/s, Delta x = %s)" % (len(rows), v0_label(self.eq9_v0), dx))
            an.run(f, ["fit", "eq9", "eq9.csv", "--mass", "wall_mass_kg", "--dx", dx, "--eta", ETA],
                   "eq9.json")
        else:
            f.message = "not enough table1 points with %s (%d; need 3)" % (dx, len(rows))

        # Eq. 11 on the collapse of Fig. 10: (F_max - W*) / (a v^alpha), Eq. 7 of the soft static wall
        self.collapse = []
        e7 = self.fits["eq7_soft"]
        f = self.fits["eq11"] = Fit("eq11", "Eq. 11, constant muK (Fig. 10), dx0 and zeta fitted with it")
        f2 = self.fits["eq11_eq9"] = Fit("eq11_eq9", "Eq. 11, constant muK, dx0 and zeta held at Eq. 9's fit")
        if e7.ok:
            a, al, ws = e7.get("a"), e7.get("alpha"), e7.get("W_star_N")
            for r in self.sweep["table1"]:
                v = self.speed(r)
                if isfin(v) and v > 0:
                    self.collapse.append((r["wall_mass_kg"], (r["F_max_N"] - ws) / (a * v ** al), r))
        if len(self.collapse) >= 4:
            write_csv(fdir / "eq11.csv", ["wall_mass_kg", "F_rel"], [(m, y) for m, y, _ in self.collapse])
            log("fit Eq. 11 (%d points)" % len(self.collapse))
            base = ["fit", "eq11", "eq11.csv", "--mass", "wall_mass_kg", "--F", "F_rel"]
            if not an.run(f, base, "eq11.json") and self.fits["eq9"].ok:
                e9 = self.fits["eq9"]
                first = f.message
                if an.run(f, base + ["--dx0", e9.get("dx0_m"), "--zeta", e9.get("zeta")], "eq11.json"):
                    f.note = "the first attempt from the paper's start failed (%s); restarted from Eq. 9's fit" % first
            if self.fits["eq9"].ok:
                e9 = self.fits["eq9"]
                an.run(f2, base + ["--fix-displacement", "--dx0", e9.get("dx0_m"), "--zeta", e9.get("zeta")],
                       "eq11_eq9.json")
            else:
                f2.message = "Eq. 9 fit unavailable"
        else:
            why = "the Eq. 7 fit failed" if not e7.ok else "%d table1 points" % len(self.collapse)
            f.message = f2.message = "not fitted: %s" % why

        # Eq. 17, the master curve, on table1
        pts = [(r["wall_mass_kg"], self.speed(r), r["F_max_N"]) for r in self.sweep["table1"] if isfin(self.speed(r))]
        for model in ("dynamic", "constant"):
            f = self.fits["master_" + model] = Fit("master_" + model, "Eq. 17 with %s (Fig. 13)" % (
                "the dynamic K~ of Eq. 13" if model == "dynamic" else "constant muK"))
            if len(pts) < 8:
                f.message = "not fitted: %d table1 points (need 8)" % len(pts)
                continue
            write_csv(fdir / "master.csv", ["wall_mass_kg", "v_impact_mps", "F_max_N"], pts)
            log("fit Eq. 17, %s K (%d points)" % (model, len(pts)))
            base = ["fit", "master", "master.csv", "--mass", "wall_mass_kg", "--v", "v_impact_mps", "--F", "F_max_N",
                    "--model", model]
            name = "master_%s.json" % model
            if an.run(f, base, name):
                continue
            first = f.message
            e11 = self.fits["eq11"]
            if e11.ok:
                start = ["--dx0", e11.get("dx0_m"), "--zeta", e11.get("zeta")]
                if an.run(f, base + start, name):
                    f.note = "first attempt failed (%s); restarted from Eq. 11's dx0, zeta" % first
                elif an.run(f, base + start + ["--fix-displacement"], name):
                    f.note = ("the joint fit failed (%s); dx0, zeta held at Eq. 11's fit" % first)

        # Eq. 7 per projectile radius (Fig. 12)
        self.radius_fits = []
        by_r = {}
        for r in self.sweep["fig12"]:
            if isfin(self.speed(r)) and isfin(r["projectile_radius_m"]):
                by_r.setdefault(round(r["projectile_radius_m"], 6), []).append(r)
        wfix = e7.get("W_star_N") if e7.ok else float("nan")
        if not isfin(wfix):
            ws = [r["W_star_N"] for r in self.sweep["fig12"] if isfin(r["W_star_N"])]
            wfix = sum(ws) / len(ws) if ws else float("nan")
        for rp in sorted(by_r):
            rows = by_r[rp]
            f = Fit("eq7_rp_%g" % rp, "Eq. 7 at r_p = %g mm" % (rp * 1e3))
            nv = len({round(self.speed(r), 6) for r in rows})
            pts = [(self.speed(r), r["F_max_N"]) for r in rows]
            extra = []
            if nv < 5:
                if isfin(wfix):
                    extra = ["--fix-wstar", wfix]
                    f.note = "%d speeds: W* held at %s N (%s)" % (nv, fmt(wfix), "Eq. 7 of fig9" if e7.ok else
                                                                    "mean rest force of the fig12 runs")
                elif nv < 4:
                    f.message = "not fitted: %d speeds and no W* to hold" % nv
                    self.radius_fits.append((rp, f, rows))
                    continue
            self._fit_eq7(an, f, pts, "eq7_rp_%gmm" % (rp * 1e3), extra)
            self.radius_fits.append((rp, f, rows))
            self.fits[f.name] = f

    def _fit_eq7(self, an, f, pts, stem, extra=()):
        if len(pts) < 3 + (0 if "--fix-wstar" in extra else 1):
            f.message = "not fitted: %d points" % len(pts)
            return
        write_csv(self.out / "fits" / (stem + ".csv"), ["v_impact_mps", "F_max_N"], pts)
        log("fit Eq. 7 for %s (%d points)" % (f.label, len(pts)))
        an.run(f, ["fit", "eq7", stem + ".csv", "--v", "v_impact_mps", "--F", "F_max_N"] + list(extra), stem + ".json")

    # ---- trend checks ----
    def check_monotonic(self):
        groups = self.table1_by_v0()
        tol = self.args.monotonic_tol
        res = {"statement": "F_max falls monotonically as M_w falls, for every v0", "tolerance_N": tol,
               "per_v0": []}
        if not groups:
            res["status"] = "NOT EVALUATED"
            res["reason"] = "no table1 sweep"
            self.checks["monotonic"] = res
            return
        ok = True
        for v0, rows in groups.items():
            viol = []
            for hv, lt in zip(rows, rows[1:]):
                d = lt["F_max_N"] - hv["F_max_N"]
                if d > tol:
                    viol.append({"heavier_kg": hv["wall_mass_kg"], "lighter_kg": lt["wall_mass_kg"],
                                 "F_heavier_N": hv["F_max_N"], "F_lighter_N": lt["F_max_N"], "excess_N": d,
                                 "excess_rel": d / hv["F_max_N"] if hv["F_max_N"] else float("nan")})
            ok = ok and not viol and len(rows) >= 2
            # the trend on average, for noisy data: rank correlation of F_max with M_w, and the walls that slid
            # during their release (Delta x > SLID_M) against those that held
            tau, p = kendall([r["wall_mass_kg"] for r in rows], [r["F_max_N"] for r in rows])
            slid = [r["F_max_N"] for r in rows if isfin(r.get("dx_release_m")) and r["dx_release_m"] > SLID_M]
            held = [r["F_max_N"] for r in rows if isfin(r.get("dx_release_m")) and r["dx_release_m"] <= SLID_M]
            res["per_v0"].append({"v0_mps": v0, "v0_label": v0_label(v0), "masses": len(rows),
                                  "kendall_tau": tau, "p_one_sided": p,
                                  "slid": dict(zip(("n", "mean_N", "sd_N"), (len(slid),) + mean_sd(slid))),
                                  "held": dict(zip(("n", "mean_N", "sd_N"), (len(held),) + mean_sd(held))),
                                  "pairs": max(0, len(rows) - 1), "violations": viol,
                                  "F_heaviest_N": rows[0]["F_max_N"], "F_lightest_N": rows[-1]["F_max_N"],
                                  "M_heaviest_kg": rows[0]["wall_mass_kg"], "M_lightest_kg": rows[-1]["wall_mass_kg"]})
        res["status"] = "PASS" if ok else "FAIL"
        self.checks["monotonic"] = res
        log("check monotonic F_max(M_w): %s" % res["status"])

    def check_alpha_rp(self):
        res = {"statement": "alpha does not depend on r_p", "criterion":
               "the alphas are consistent with one common value: chi^2 of their deviations from the weighted mean "
               "(weights 1/sigma^2), p-value >= %g" % ALPHA_P_MIN, "per_radius": []}
        good = []
        for rp, f, rows in self.radius_fits:
            entry = {"r_p_m": rp, "points": len(rows), "ok": f.ok, "message": f.message, "note": f.note}
            if f.ok:
                entry.update(alpha=f.get("alpha"), alpha_sigma=f.get("alpha_sigma"), a=f.get("a"),
                             a_sigma=f.get("a_sigma"), W_star_N=f.get("W_star_N"))
                if isfin(f.get("alpha")) and isfin(f.get("alpha_sigma")) and f.get("alpha_sigma") > 0:
                    good.append((rp, f.get("alpha"), f.get("alpha_sigma")))
            res["per_radius"].append(entry)
        if len(good) < 2:
            res["status"] = "NOT EVALUATED"
            res["reason"] = ("no fig12 sweep" if not self.sweep["fig12"] else
                             "%d radii with a fitted alpha and a finite uncertainty (need 2)" % len(good))
        else:
            worst = None
            for i in range(len(good)):
                for j in range(i + 1, len(good)):
                    z = abs(good[i][1] - good[j][1]) / math.hypot(good[i][2], good[j][2])
                    if worst is None or z > worst[0]:
                        worst = (z, good[i][0], good[j][0])
            w = [1 / s ** 2 for _, _, s in good]
            mean = sum(wi * a for wi, (_, a, _) in zip(w, good)) / sum(w)
            chi2 = sum(((a - mean) / s) ** 2 for _, a, s in good)
            pval = chi2_survival(chi2, len(good) - 1)
            res.update(weighted_mean=mean, weighted_mean_sigma=1 / math.sqrt(sum(w)), chi2=chi2,
                       dof=len(good) - 1, p_value=pval, worst_pair_sigmas=worst[0], worst_pair_m=[worst[1], worst[2]],
                       status="PASS" if pval >= ALPHA_P_MIN else "FAIL")
        self.checks["alpha_rp"] = res
        log("check alpha(r_p): %s" % res["status"])

    # ---- figures ----
    def figure(self, key, title, png, sweeps):
        fig = Figure(key, title, png, sweeps)
        self.figures.append(fig)
        return fig

    def render(self, fig, script, **kw):
        log("render %s" % fig.png)
        fig.ok, msg = self.plot.render(fig.png, script, **kw)
        if not fig.ok:
            fig.note = (fig.note + "; " if fig.note else "") + msg
            log("  FAILED: %s" % msg)

    def log_series(self, r, tag, t_from=None):
        """The run's F_base(t - t_contact) in ms, decimated, as a data file; (path, t_contact, note) or None."""
        p = self.run_dir(r) / "impact.log"
        if not p.exists():
            return None
        try:
            lg = read_log(p)
        except (OSError, InputError) as e:
            self.notes.append("Unreadable %s: %s" % (p, e))
            return None
        tc, note = contact_time(read_summary(self.run_dir(r)), lg)
        t = [(x - tc) * 1e3 for x in lg["time"]]
        f = lg["F_base"]
        if t_from is not None:
            i0 = bisect.bisect_left(t, t_from)
            t, f = t[i0:], f[i0:]
        pts = decimate(t, f, self.args.max_log_points)
        return self.plot.data("log_%s.dat" % tag, pts, "t - t_contact [ms], F_base [N]"), tc, note

    def fig04(self):
        fig = self.figure("fig4", "Fig. 4: side view of the bed before, during and after the impact", "fig04_snapshots.png",
                          ["table1 (reference run)"])
        cands = []
        ref = self.reference_run()
        if ref is not None:
            cands.append(ref)
        cands += [r for r in self.runs if r is not ref]
        src = next((r for r in cands if (self.run_dir(r) / "impact.data").exists()), None)
        if src is None:
            fig.note = "no run directory has impact.data (the runner writes it for the reference case with " \
                       "impact --data-every N)"
            return
        path = self.run_dir(src) / "impact.data"
        fig.sweeps = ["%s (run %s)" % (src["sweep"], src["run"] or src["dir"])]
        try:
            frames = index_xballs(path)
        except (OSError, InputError, ValueError) as e:
            fig.note = "unreadable %s: %s" % (path, e)
            return
        if not frames:
            fig.note = "%s has no frames" % path
            return
        summ = read_summary(self.run_dir(src))
        tc, tp = fnum(summ.get("t_contact_s")), fnum(summ.get("t_peak_s"))
        t0 = fnum(summ.get("t_start_s"))  # .data frames carry the simulation clock, the log the run's own
        times = [fr[0] - (t0 if isfin(t0) else 0.0) for fr in frames]
        if isfin(tc) and times[0] < tc:
            ib = max(i for i, t in enumerate(times) if t < tc)
            tpk = tc + (tp if isfin(tp) else 0.0)
            id_ = min(range(len(times)), key=lambda i: (abs(times[i] - tpk), i == ib))
            choice = [("before", ib), ("during", id_), ("after", len(frames) - 1)]
            fig.note = "frames at t = %s ms (before contact), %s ms (nearest the peak at %s ms), %s ms (last) " \
                       "from the start of the run" % (fmt(times[ib] * 1e3), fmt(times[id_] * 1e3), fmt(tpk * 1e3),
                                                      fmt(times[-1] * 1e3))
        else:
            choice = [("first", 0), ("middle", len(frames) // 2), ("last", len(frames) - 1)]
            tc = float("nan")
            fig.note = "no t_contact_s before the first frame: first, middle and last frames shown"
        panels, vmax, ztop, xlo, xhi = [], 1e-6, 0.0, None, None
        for label, i in choice:
            _, off, n, bounds = frames[i]
            t = times[i]  # on the run's clock
            grains, proj = read_xballs_frame(path, off, n)
            grains.sort(key=lambda g: -g[1])  # far (large y) first, the near ones drawn over them
            speeds = sorted(g[4] for g in grains)
            if speeds:
                vmax = max(vmax, speeds[min(len(speeds) - 1, int(0.99 * len(speeds)))])
                ztop = max(ztop, max(g[2] + g[3] for g in grains))
            for p in proj:
                if label != "after" and label != "last":
                    ztop = max(ztop, p[2] + p[3])
            xlo = bounds[0] if xlo is None else min(xlo, bounds[0])
            xhi = bounds[3] if xhi is None else max(xhi, bounds[3])
            gfile = self.plot.data("snap_%s_grains.dat" % label, [(g[0], g[2], g[3], g[4]) for g in grains],
                                   "x z r |v|")
            pfile = self.plot.data("snap_%s_projectile.dat" % label, [(p[0], p[2], p[3], p[4]) for p in proj] or
                                   [(float("nan"),) * 4], "x z r |v|")
            dt = "t − t_c = %s ms" % fmt((t - tc) * 1e3, 3) if isfin(tc) else "t = %s ms" % fmt(t * 1e3, 3)
            panels.append((label, dt, gfile, pfile, bounds[2]))
        zlo = min(p[4] for p in panels)
        ztop = ztop + 0.1 * (ztop - zlo)
        lay = [(0.25, 0.5), (0.0, 0.0), (0.5, 0.0)]
        s = [gp_palette(), "set cbrange [0:%g]" % vmax, "set multiplot", "unset key",
             "set xlabel 'x [m]'", "set ylabel 'z [m]'", "set size ratio -1",
             "set xrange [%g:%g]" % (xlo, xhi), "set yrange [%g:%g]" % (zlo, ztop)]
        for k, (label, dt, gfile, pfile, _) in enumerate(panels):
            ox, oy = lay[k]
            s += ["set origin %g,%g" % (ox, oy), "set size 0.5,0.5",
                  "set title %s" % gp_str("%s: %s" % (label, dt))]
            s.append("set colorbox" if k == 0 else "unset colorbox")
            s.append("set cblabel '|v| [m/s]'")
            s.append("plot %s using 1:2:3:4 with circles lc palette fs solid 1.0 noborder, "
                     "%s using 1:2:3 with circles lc rgb 'black' fs solid 1.0 noborder" % (gp_str(gfile), gp_str(pfile)))
        s.append("unset multiplot")
        fig.caption = ("x-z projection of the bed of %s; grains coloured by their speed |v| (0 to %s m/s, the 99th "
                       "percentile over the three frames), the projectile in black." % (fig.sweeps[0], fmt(vmax, 3)))
        aspect = (ztop - zlo) / max(xhi - xlo, 1e-12)
        height = int(min(1400, max(500, 2 * (600 * 0.72 * aspect + 130))))
        self.render(fig, "\n".join(s), width=1200, height=height)

    def fig06(self):
        fig = self.figure("fig6", "Fig. 6: F_base(t) of the reference case (M_w = 3.4914 kg, v0 = 10 m/s)",
                          "fig06_reference_force.png", ["table1"])
        ref = self.reference_run()
        if ref is None:
            fig.note = "no done run with M_w = 3.4914 kg and v0 = 10 m/s"
            return
        fig.sweeps = [ref["sweep"]]
        ser = self.log_series(ref, "reference")
        summ = read_summary(self.run_dir(ref))
        wstar = ref["W_star_N"] if isfin(ref["W_star_N"]) else fnum(summ.get("W_star_N"))
        self.reference = {"sweep": ref["sweep"], "run": ref["run"], "dir": ref["dir"], "F_max_N": ref["F_max_N"],
                          "W_star_N": wstar, "t_peak_s": ref["t_peak_s"], "v_impact_mps": ref["v_impact_mps"],
                          "weight_N": fnum(summ.get("weight_N"))}
        if ser is None:
            fig.note = "the reference run %s has no impact.log" % self.run_dir(ref)
            return
        dfile, tc, note = ser
        fig.note = note
        s = ["set xlabel 't − t_{contact} [ms]'", "set ylabel 'F_{base} [N]'", "set key outside below",
             "set autoscale xfix"]
        plots = ["%s using 1:2 with lines lw 1.5 lc rgb '#1f4fd8' title 'F_{base}(t), M_w = %s kg, v_0 = 10 m/s'"
                 % (gp_str(dfile), fm(ref["wall_mass_kg"]))]
        if isfin(wstar):
            plots.append("%g with lines dt 2 lc rgb 'gray30' title 'W^* at rest = %s N'" % (wstar, fmt(wstar, 3)))
        plots.append("%g with lines dt 3 lc rgb '#d62728' title 'paper: peak ≈ 60 N'" % PAPER["peak"])
        s.append("plot " + ", ".join(plots))
        fig.caption = ("Force on the base (Eq. 6) of the run %s against the time from first contact; peak %s N "
                       "(paper: about 60 N), rest force %s N (paper: close to 5 N)." %
                       (ref["dir"], fmt(ref["F_max_N"]), fmt(wstar)))
        self.render(fig, "\n".join(s))

    def panels(self, n):
        cols = 1 if n == 1 else 2
        return int(math.ceil(n / cols)), cols

    def fig07(self):
        fig = self.figure("fig7", "Fig. 7: F_base(t) for every wall mass, one panel per v0", "fig07_force_vs_time.png",
                          ["table1"])
        groups = self.table1_by_v0()
        if not groups:
            fig.note = "no table1 sweep"
            return
        nrow, ncol = self.panels(len(groups))
        s = ["set multiplot layout %d,%d" % (nrow, ncol), "set xlabel 't − t_{contact} [ms]'",
             "set ylabel 'F_{base} [N]'", "set key top right font ',8' samplen 2", "set autoscale xfix"]
        missing = 0
        letters = "abcdefghijklmnop"
        for k, (v0, rows) in enumerate(groups.items()):
            plots = []
            for j, r in enumerate(rows):
                ser = self.log_series(r, "t1_%s_%d" % (fmt(v0, 4), j), t_from=-1.0)
                if ser is None:
                    missing += 1
                    continue
                title = "notitle"
                if j == 0 or j == len(rows) - 1:
                    title = "title %s" % gp_str("M_w = %s kg" % fm(r["wall_mass_kg"]))
                plots.append("%s using 1:2 with lines lw 1 lc rgb '%s' %s" % (gp_str(ser[0]),
                                                                           rainbow(self.rank(r["wall_mass_kg"])), title))
            s.append("set title %s" % gp_str("(%s) v_0 = %s m/s, %d masses" % (letters[k], v0_label(v0), len(rows))))
            s.append("plot " + ", ".join(plots) if plots else "plot NaN notitle")
        s.append("unset multiplot")
        if missing:
            fig.note = "%d table1 runs without a readable impact.log are not drawn" % missing
        fig.caption = ("Force on the base against the time from first contact (from 1 ms before), every Table I mass "
                       "present; colour from blue (largest M_w) to red (lightest), as in the paper.")
        self.render(fig, "\n".join(s), width=1200, height=900 if nrow > 1 else 500)

    def fig08(self):
        fig = self.figure("fig8", "Fig. 8: F_max vs M_w, one series per v0", "fig08_fmax_vs_mass.png", ["table1"])
        groups = self.table1_by_v0()
        if not groups:
            fig.note = "no table1 sweep"
            return
        s = [gp_palette(), "set cbrange [0:1]", "unset colorbox", "set logscale x", "set xlabel 'M_w [kg]'",
             "set ylabel 'F_{base}^{max} [N]'", "set key top left"]
        plots = []
        for k, (v0, rows) in enumerate(groups.items()):
            d = self.plot.data("fig8_v%s.dat" % fmt(v0, 4), [(r["wall_mass_kg"], r["F_max_N"],
                                                              self.rank(r["wall_mass_kg"])) for r in rows],
                               "M_w F_max rank")
            pt = [7, 5, 9, 11, 13, 15][k % 6]
            plots.append("%s using 1:2 with lines lc rgb 'gray60' notitle" % gp_str(d))
            plots.append("%s using 1:2:3 with points pt %d ps 1.3 lc palette notitle" % (gp_str(d), pt))
            plots.append("NaN with linespoints pt %d lc rgb 'gray30' title %s" % (pt, gp_str("v_0 = %s m/s" %
                                                                                           v0_label(v0))))
        s.append("plot " + ", ".join(plots))
        fig.caption = ("Maximum base force against the wall mass for each v0 (symbols); colour by mass from blue "
                       "(largest) to red (lightest).")
        self.render(fig, "\n".join(s))

    def fig09(self):
        fig = self.figure("fig9", "Fig. 9: F_max vs impact speed at M_w = 3.49 kg with the Eq. 7 fit",
                          "fig09_fmax_vs_v.png", ["fig9"])
        f = self.fits["eq7_soft"]
        pts = [(self.speed(r), r["F_max_N"]) for r in self.sweep["fig9"] if isfin(self.speed(r))]
        if not pts and f.note:
            pts = [(self.speed(r), r["F_max_N"]) for r in self.sweep["table1"]
                   if same_mass(r["wall_mass_kg"], STATIC_MASS) and isfin(self.speed(r))]
            fig.sweeps = ["table1 (M_w = 3.4914 kg; no fig9 sweep)"]
        if not pts:
            fig.note = "no fig9 sweep"
            return
        vmax = max(v for v, _ in pts) * 1.05
        d = self.plot.data("fig9_points.dat", sorted(pts), "v F_max")
        plots = ["%s using 1:2 with points pt 3 ps 1.6 lc rgb '#1f4fd8' title 'simulation'" % gp_str(d)]
        if f.ok:
            c = self.plot.data("fig9_fit.dat", [(v, eq7(v, f.get("a"), f.get("alpha"), f.get("W_star_N")))
                                                for v in [vmax * i / 200 for i in range(201)]])
            plots.append("%s with lines lw 2 lc rgb 'black' title %s" % (gp_str(c), gp_str(
                "Eq. 7: a = %s, α = %s, W^* = %s N" % (fmt(f.get("a"), 3), fmt(f.get("alpha"), 3),
                                                       fmt(f.get("W_star_N"), 3)))))
        else:
            fig.note = "Eq. 7 fit failed: %s" % f.message
        plots.append("2.49*x**1.36 + 5.19 with lines dt 2 lc rgb 'gray50' title 'paper: a = 2.49, α = 1.36, "
                     "W^* = 5.19 N'")
        s = ["set xlabel 'v [m/s]'", "set ylabel 'F_{base}^{max} [N]'", "set key top left", "set xrange [0:%g]" % vmax,
             "set samples 300", "plot " + ", ".join(plots)]
        fig.caption = ("Maximum base force against the impact speed v (v_impact_mps) at the static wall, with our "
                       "Eq. 7 fit (black) and the paper's (grey dashed).")
        self.render(fig, "\n".join(s))

    def fig10(self):
        fig = self.figure("fig10", "Fig. 10: the collapse (F_max − W*)/(a v^α) vs M_w with Eqs. 11 and 13",
                          "fig10_collapse.png", ["table1", "fig9 (Eq. 7)"])
        if not self.collapse:
            fig.note = ("no table1 sweep" if not self.sweep["table1"] else
                        "Eq. 7 fit unavailable: %s" % self.fits["eq7_soft"].message)
            return
        ys = [y for _, y, _ in self.collapse]
        span = max(max(ys) - min(ys), 0.05)
        s = ["set logscale x", "set xlabel 'M_w [kg]'", "set ylabel '(F_{base}^{max} − W^*) / (a v^α)'",
             "set key outside below maxrows 3", "set yrange [%g:%g]" % (min(ys) - 0.15 * span, max(ys) + 0.15 * span)]
        plots = []
        groups = {}
        for m, y, r in self.collapse:
            groups.setdefault(v0_key(r["v0_mps"]), []).append((m, y))
        for k, (v0, pts) in enumerate(sorted(groups.items(), key=lambda kv: -kv[0])):
            d = self.plot.data("fig10_v%s.dat" % fmt(v0, 4), sorted(pts))
            plots.append("%s using 1:2 with points pt %d ps 1.3 lc rgb '%s' title %s" % (
                gp_str(d), [7, 5, 9, 11, 13][k % 5], SERIES[k % len(SERIES)], gp_str("v_0 = %s m/s" % v0_label(v0))))
        ms = [m for m, _, _ in self.collapse]
        grid = logspace(min(ms) * 0.95, max(ms) * 1.05)
        f = self.fits["eq11"]
        if f.ok:
            muk, dx0, zeta = f.get("muK"), f.get("dx0_m"), f.get("zeta")
            c1 = self.plot.data("fig10_eq11.dat", [(m, janssen_constant(m, muk, dx0, zeta)) for m in grid])
            c2 = self.plot.data("fig10_eq13.dat", [(m, janssen_dynamic(m, muk, dx0, zeta)) for m in grid])
            plots.append("%s with lines lw 2 lc rgb 'black' title %s" % (gp_str(c1), gp_str(
                "Eq. 11, μK = %s, Δx_0 = %s m, ζ = %s" % (fmt(muk, 3), fmt(dx0, 3), fmt(zeta, 4)))))
            plots.append("%s with lines lw 2 dt 2 lc rgb '#d62728' title %s" % (gp_str(c2), gp_str(
                "Eq. 13, μ_{eff} K\u0303 (μ_{eff} = %s)" % fmt(f.get("mu_eff"), 3))))
        else:
            fig.note = "Eq. 11 fit failed: %s" % f.message
        cp = self.plot.data("fig10_paper.dat", [(m, janssen_constant(m, PAPER["muK"], PAPER["dx0"], PAPER["zeta"]))
                                                for m in grid])
        plots.append("%s with lines dt 3 lc rgb 'gray50' title 'paper Eq. 11 (μK = 1.59, Δx_0 = 29.8 m, ζ = 102.3)'"
                     % gp_str(cp))
        s.append("plot " + ", ".join(plots))
        fig.caption = ("F_max of every table1 run minus W*, divided by a v^α (Eq. 7 of the static wall), against "
                       "M_w; the Janssen-like Eq. 11 with constant μK (black) and Eq. 13's dynamic K~ with the same "
                       "μK, Δx_0, ζ (red dashed).")
        self.render(fig, "\n".join(s))

    def fig11(self):
        fig = self.figure("fig11", "Fig. 11: stiff grains (k = 1.2e6 N/m), F_max vs v with Eq. 7, beside the soft "
                          "ones", "fig11_stiff.png", ["fig11", "fig9"])
        stiff = [(self.speed(r), r["F_max_N"]) for r in self.sweep["fig11"] if isfin(self.speed(r))]
        if not stiff:
            fig.note = "no fig11 sweep"
            return
        soft = [(self.speed(r), r["F_max_N"]) for r in self.sweep["fig9"] if isfin(self.speed(r))]
        vmax = max(v for v, _ in stiff + soft) * 1.05
        grid = [vmax * i / 200 for i in range(201)]
        plots = []
        notes = []
        for tag, pts, f, col, pt in (("k = 1.2e6 N/m", stiff, self.fits["eq7_stiff"], "#d62728", 7),
                                     ("k = 1.2e5 N/m", soft, self.fits["eq7_soft"], "#1f4fd8", 3)):
            if not pts:
                continue
            d = self.plot.data("fig11_%s.dat" % ("stiff" if pt == 7 else "soft"), sorted(pts))
            plots.append("%s using 1:2 with points pt %d ps 1.4 lc rgb '%s' title %s" % (gp_str(d), pt, col,
                                                                                         gp_str(tag)))
            if f.ok:
                c = self.plot.data("fig11_fit_%s.dat" % ("stiff" if pt == 7 else "soft"),
                                   [(v, eq7(v, f.get("a"), f.get("alpha"), f.get("W_star_N"))) for v in grid])
                plots.append("%s with lines lw 2 lc rgb '%s' title %s" % (gp_str(c), col, gp_str(
                    "Eq. 7: a = %s, α = %s, W^* = %s N" % (fmt(f.get("a"), 3), fmt(f.get("alpha"), 3),
                                                           fmt(f.get("W_star_N"), 3)))))
            else:
                notes.append("%s: Eq. 7 fit failed: %s" % (tag, f.message))
        plots.append("10.11*x**1.25 + 4.97 with lines dt 2 lc rgb '#ff9896' title 'paper, stiff: a = 10.11, α = 1.25'")
        plots.append("2.49*x**1.36 + 5.19 with lines dt 2 lc rgb '#aec7e8' title 'paper, soft: a = 2.49, α = 1.36'")
        fig.note = "; ".join(notes)
        s = ["set xlabel 'v [m/s]'", "set ylabel 'F_{base}^{max} [N]'", "set key top left", "set xrange [0:%g]" % vmax,
             "set samples 300", "plot " + ", ".join(plots)]
        fig.caption = ("Maximum base force against impact speed at M_w = 3.49 kg for the stiff grains (red) beside "
                       "the soft ones (blue), each with its Eq. 7 fit; the paper's fits dashed.")
        self.render(fig, "\n".join(s))

    def fig12(self):
        fig = self.figure("fig12", "Fig. 12: (F_max − W*)/a vs v^α per projectile radius", "fig12_projectile_size.png",
                          ["fig12"])
        if not self.sweep["fig12"]:
            fig.note = "no fig12 sweep"
            return
        e7 = self.fits["eq7_soft"]
        aref = e7.get("alpha") if e7.ok else PAPER["alpha"]
        src = "our Eq. 7 fit of fig9" if e7.ok else "the paper's value (no Eq. 7 fit of fig9)"
        plots, allx, failed = [], [], []
        for k, (rp, f, rows) in enumerate(self.radius_fits):
            if not f.ok:
                failed.append("%g mm: %s" % (rp * 1e3, f.message))
                continue
            pts = []
            for r in rows:
                y = (r["F_max_N"] - f.get("W_star_N")) / f.get("a")
                x = self.speed(r) ** aref
                if y > 0 and x > 0:
                    pts.append((x, y))
            if not pts:
                continue
            allx += [x for x, _ in pts]
            d = self.plot.data("fig12_r%gmm.dat" % (rp * 1e3), sorted(pts))
            plots.append("%s using 1:2 with points pt %d ps 1.5 lw 1.5 lc rgb '%s' title %s" % (
                gp_str(d), [3, 6, 8, 4, 10, 12, 14][k % 7], SERIES[k % len(SERIES)], gp_str("r_p = %g mm (α = %s)" % (rp * 1e3, fmt(f.get("alpha"), 3)))))
        if not plots:
            fig.note = "no radius with a successful Eq. 7 fit" + (": " + "; ".join(failed) if failed else "")
            return
        lo, hi = min(allx) / 1.5, max(allx) * 1.5
        s = ["set logscale xy", "set xlabel 'v^{α}  (α = %s, %s)'" % (fmt(aref, 3), src.replace("'", "")),
             "set ylabel '(F_{base}^{max} − W^*) / a'", "set key top left", "set xrange [%g:%g]" % (lo, hi),
             "plot " + ", ".join(plots + ["x with lines lw 2 lc rgb 'black' title 'y = x'"])]
        if failed:
            fig.note = "radii without a fit: " + "; ".join(failed)
        fig.caption = ("Per projectile radius, F_max minus that radius's W*, divided by its a (Eq. 7 fitted per "
                       "radius), against v^α with the reference α (%s). Points of a radius lie on a line of slope "
                       "α(r_p)/α; y = x is α independent of r_p." % src)
        self.render(fig, "\n".join(s))

    def fig13(self):
        fig = self.figure("fig13", "Fig. 13: master curve Eq. 17 per v0 against the data", "fig13_master_curve.png",
                          ["table1"])
        groups = self.table1_by_v0()
        if not groups:
            fig.note = "no table1 sweep"
            return
        nrow, ncol = self.panels(len(groups))
        fd, fc = self.fits["master_dynamic"], self.fits["master_constant"]
        ms = [r["wall_mass_kg"] for r in self.sweep["table1"]]
        grid = logspace(min(ms) * 0.95, max(ms) * 1.05)
        s = [gp_palette(), "set cbrange [0:1]", "unset colorbox", "set multiplot layout %d,%d" % (nrow, ncol),
             "set logscale x", "set xlabel 'M_w [kg]'", "set ylabel 'F_{base}^{max} [N]'",
             "set key bottom right font ',9'"]
        letters = "abcdefghijklmnop"
        for k, (v0, rows) in enumerate(groups.items()):
            vs = [self.speed(r) for r in rows if isfin(self.speed(r))]
            v = sum(vs) / len(vs) if vs else float("nan")
            d = self.plot.data("fig13_v%s.dat" % fmt(v0, 4), [(r["wall_mass_kg"], r["F_max_N"],
                                                               self.rank(r["wall_mass_kg"])) for r in rows])
            plots = ["%s using 1:2:3 with points pt 7 ps 1.2 lc palette title 'simulation'" % gp_str(d)]
            for f, style, name in ((fc, "lw 2 lc rgb 'black'", "constant K"),
                                   (fd, "lw 2 dt 2 lc rgb '#d62728'", "dynamic K\u0303")):
                if not f.ok or not isfin(v):
                    continue
                jf = janssen_dynamic if f.params.get("model") == "dynamic" else janssen_constant
                c = self.plot.data("fig13_%s_v%s.dat" % (f.name, fmt(v0, 4)), [
                    (m, f.get("a") * v ** f.get("alpha") * jf(m, f.get("muK"), f.get("dx0_m"), f.get("zeta")) +
                     f.get("W_star_N")) for m in grid])
                plots.append("%s with lines %s title %s" % (gp_str(c), style, gp_str("Eq. 17, " + name)))
            s.append("set title %s" % gp_str("(%s) v_0 = %s m/s (v = %s m/s)" % (letters[k], v0_label(v0), fmt(v, 3))))
            s.append("plot " + ", ".join(plots))
        s.append("unset multiplot")
        bad = ["%s: %s" % (f.label, f.message) for f in (fc, fd) if not f.ok]
        fig.note = "; ".join(bad)
        fig.caption = ("F_max against M_w for each v0 (points coloured by mass), with the master curve Eq. 17 fitted "
                       "to all table1 runs: constant μK (black solid) and dynamic K~ of Eq. 13 (red dashed), "
                       "evaluated at the panel's mean impact speed.")
        self.render(fig, "\n".join(s), width=1200, height=900 if nrow > 1 else 500)

    def dx_key(self):
        return "dx_max_m" if self.args.dx == "impact" else "dx_total_m"

    def fig_dx(self):
        fig = self.figure("dx", "Δx vs M_w with the Eq. 9 fit", "fig_dx_vs_mass.png", ["table1"])
        groups = self.table1_by_v0()
        if not groups:
            fig.note = "no table1 sweep"
            return
        plots, ys, ms = [], [], []
        for k, (v0, rows) in enumerate(groups.items()):
            dx = self.dx_key()
            pts = [(r["wall_mass_kg"], r[dx]) for r in rows if isfin(r[dx]) and r[dx] > 0]
            if not pts:
                continue
            ys += [y for _, y in pts]
            ms += [m for m, _ in pts]
            d = self.plot.data("dx_v%s.dat" % fmt(v0, 4), sorted(pts))
            plots.append("%s using 1:2 with linespoints pt %d lc rgb '%s' title %s" % (
                gp_str(d), [7, 5, 9, 11, 13][k % 5], SERIES[k % len(SERIES)], gp_str("v_0 = %s m/s" % v0_label(v0))))
        if not plots:
            fig.note = "no positive %s in table1" % self.dx_key()
            return
        f = self.fits["eq9"]
        if f.ok:
            grid = logspace(min(ms) * 0.95, max(ms) * 1.05)
            c = self.plot.data("dx_eq9.dat", [(m, f.get("dx0_m") * math.exp(-f.get("zeta") * ETA * m)) for m in grid])
            plots.append("%s with lines lw 2 lc rgb 'black' title %s" % (gp_str(c), gp_str(
                "Eq. 9 (v_0 = %s m/s): Δx_0 = %s m, ζ = %s" % (v0_label(self.eq9_v0), fmt(f.get("dx0_m"), 3),
                                                               fmt(f.get("zeta"), 4)))))
        else:
            fig.note = "Eq. 9 fit failed: %s" % f.message
        lo, hi = min(ys), max(ys)
        ylabel = "Δx = max. wall displacement in the impact [m]" if self.args.dx == "impact" else \
            "Δx = wall displacement from X_0, release + impact [m]"
        s = ["set logscale xy", "set xlabel 'M_w [kg]'", "set ylabel '%s'" % ylabel,
             "set key bottom left", "set yrange [%g:%g]" % (lo / 3, hi * 3), "set format y '10^{%L}'",
             "plot " + ", ".join(plots)]
        what = ("The movable wall's maximum displacement during the impact" if self.args.dx == "impact" else
                "The movable wall's largest displacement from X_0, its release's and the impact's together (`--dx total`)")
        fig.caption = ("%s against its mass, each v0, with the Eq. 9 fit to the v0 = %s m/s runs (paper: Δx_0 = "
                       "29.8 m, ζ = 102.3)." % (what, v0_label(self.eq9_v0)))
        self.render(fig, "\n".join(s))

    # ---- writing ----
    def comparison_rows(self):
        rows = []

        def add(quantity, fit, key, paper, sigma_key=None, paper_note=""):
            if fit is None or not fit.ok:
                ours = "failed" if fit is not None and fit.commands else "—"
                rows.append((quantity, ours, paper_note or fmt(paper), "n/a", None))
                return
            v = fit.get(key)
            s = fit.get(sigma_key if sigma_key else key + "_sigma")
            rows.append((quantity, pm(v, s), paper_note or fmt(paper), rel(v, paper), v))

        e7, e7s = self.fits.get("eq7_soft"), self.fits.get("eq7_stiff")
        add("Eq. 7 soft: a [N/(m/s)^α]", e7, "a", PAPER["a"])
        add("Eq. 7 soft: α", e7, "alpha", PAPER["alpha"])
        add("Eq. 7 soft: W* [N]", e7, "W_star_N", PAPER["W*"])
        add("Eq. 16 soft: β", e7, "beta", PAPER["beta"], paper_note="2.125 (α = 1.36; text: ≈ 2.1)")
        add("Eq. 7 stiff: a [N/(m/s)^α]", e7s, "a", PAPER["a_stiff"])
        add("Eq. 7 stiff: α", e7s, "alpha", PAPER["alpha_stiff"])
        add("Eq. 7 stiff: W* [N]", e7s, "W_star_N", PAPER["W*_stiff"])
        add("Eq. 16 stiff: β", e7s, "beta", PAPER["beta_stiff"], paper_note="1.667 (α = 1.25; text: ≈ 1.6)")
        e9, e11, e11b = self.fits.get("eq9"), self.fits.get("eq11"), self.fits.get("eq11_eq9")
        add("Eq. 9: Δx_0 [m]", e9, "dx0_m", PAPER["dx0"])
        add("Eq. 9: ζ", e9, "zeta", PAPER["zeta"])
        add("Eq. 11: μK", e11, "muK", PAPER["muK"])
        add("Eq. 11: Δx_0 [m] (fitted with μK)", e11, "dx0_m", PAPER["dx0"])
        add("Eq. 11: ζ (fitted with μK)", e11, "zeta", PAPER["zeta"])
        add("Eq. 13: μ_eff = μK / K~(η 3.49 kg)", e11, "mu_eff", PAPER["mu_eff"])
        add("Eq. 13: K~(η 3.49 kg)", e11, "K_tilde_ref", PAPER["mu_eff"], paper_note="1.29 (the quoted μ_eff)")
        add("Eq. 11 with Eq. 9's Δx_0, ζ: μK", e11b, "muK", PAPER["muK"])
        for model in ("dynamic", "constant"):
            f = self.fits.get("master_" + model)
            tag = "Eq. 17 (%s K): " % model
            add(tag + "a", f, "a", PAPER["a"])
            add(tag + "α", f, "alpha", PAPER["alpha"])
            add(tag + "W* [N]", f, "W_star_N", PAPER["W*"])
            add(tag + "μK", f, "muK", PAPER["muK"])
            if model == "dynamic":
                add(tag + "μ_eff", f, "mu_eff", PAPER["mu_eff"])
        ref = self.reference
        if ref:
            rows.append(("Reference peak F_base^max [N] (3.4914 kg, 10 m/s)", fmt(ref["F_max_N"]), "≈ 60",
                         rel(ref["F_max_N"], PAPER["peak"]), ref["F_max_N"]))
            rows.append(("Reference rest force W* [N] (Fig. 6 plateau)", fmt(ref["W_star_N"]), "close to 5",
                         rel(ref["W_star_N"], PAPER["rest"]), ref["W_star_N"]))
            if isfin(ref.get("weight_N")):
                rows.append(("Weight of the grains [N]", fmt(ref["weight_N"]), "9.87",
                             rel(ref["weight_N"], PAPER["weight"]), ref["weight_N"]))
        else:
            rows.append(("Reference peak F_base^max [N] (3.4914 kg, 10 m/s)", "—", "≈ 60", "n/a", None))
        return rows

    def budget_table(self):
        """The wall-clock budget by part: the fills and releases of the sweep directory (their fill.json /
        release.json) and the done impacts of each sweep (results.csv). Every run uses one core, so the sum is
        core-time; a run that was resumed after a kill records only the time of its last part."""
        parts = []
        for kind, result in (("fill", "fill.json"), ("release", "release.json")):
            times = []
            for p in sorted((self.sweep_out / (kind + "s")).glob("*/" + result)):
                try:
                    w = json.load(open(p)).get("wall_s")
                except (OSError, ValueError):
                    continue
                if isinstance(w, (int, float)) and math.isfinite(w):
                    times.append(float(w))
            parts.append((kind + "s", times))
        for s in SWEEPS:
            parts.append(("impacts, " + s, [r["wall_s"] for r in self.runs if r["sweep"] == s and isfin(r["wall_s"])]))
        parts = [(name, t) for name, t in parts if t]
        if not parts:
            return []
        md = ["Wall-clock budget (one core per run; a resumed run counts only its last part):", "",
              "| part | runs | per run: min / median / max | sum |", "|---|---|---|---|"]
        total = 0.0
        for name, t in parts:
            t = sorted(t)
            total += sum(t)
            md.append("| %s | %d | %.0f / %.0f / %.0f s | %.0f s (%.2f h) |" % (
                name, len(t), t[0], t[len(t) // 2], t[-1], sum(t), sum(t) / 3600))
        md.append("| all | %d | | %.0f s (%.2f h); on two cores at best %.2f h |" % (
            sum(len(t) for _, t in parts), total, total / 3600, total / 7200))
        md.append("")
        return md

    def write(self):
        a = self.args
        md = []
        title = a.title or "Reproduction of 'Impact on a granular bed with a movable wall': figures and comparison"
        md.append("# " + title)
        md.append("")
        md.append("Generated %s by `scripts/report.py` from `%s` (analyse: `%s`, Table I masses: %s)." % (
            datetime.datetime.now().strftime("%Y-%m-%d %H:%M"), self.sweep_out, self.analyse.path, self.masses_source))
        md.append("")
        if a.preamble:
            md.append(Path(a.preamble).read_text().rstrip())
            md.append("")

        md.append("## Runs")
        md.append("")
        md.append("| sweep | done | not done | expected | wall-clock (sum) | max overlap ratio | max abs(energy error) |")
        md.append("|---|---|---|---|---|---|---|")
        expected = {"table1": len(self.masses) * 4 if self.masses else None}
        for s in SWEEPS:
            rows = [r for r in self.runs if r["sweep"] == s]
            nd = len([r for r in self.failed if r["sweep"] == s])
            ws = sum(r["wall_s"] for r in rows if isfin(r["wall_s"]))
            ov = [r["max_overlap_ratio"] for r in rows if isfin(r["max_overlap_ratio"])]
            ee = [abs(r["energy_error"]) for r in rows if isfin(r["energy_error"])]
            md.append("| %s | %d | %d | %s | %s | %s | %s |" % (
                s, len(rows), nd, expected.get(s) or "—", ("%.0f s (%.2f h)" % (ws, ws / 3600)) if rows else "—",
                fmt(max(ov)) if ov else "—", fmt(max(ee)) if ee else "—"))
        md.append("")
        md += self.budget_table()
        if self.failed:
            md.append("Runs not done (skipped):")
            md.append("")
            for r in self.failed:
                md.append("- %s `%s` (status %s, M_w = %s kg, v0 = %s m/s, r_p = %s m, dir `%s`)" % (
                    r["sweep"], r["run"], r["status"] or "empty", fm(r["wall_mass_kg"]), fmt(r["v0_mps"]),
                    fmt(r["projectile_radius_m"]), r["dir"]))
            md.append("")
        if self.sweep["table1"] and self.masses:
            have = {fmt(r["wall_mass_kg"], 5) for r in self.sweep["table1"]}
            miss = [m for m in self.masses if fmt(m, 5) not in have]
            if miss:
                md.append("Table I masses with no done table1 run (%d of %d): %s kg." % (len(miss), len(self.masses),
                                                                                     ", ".join(fm(m) for m in miss)))
                md.append("")
        if self.notes:
            md.append("Notes:")
            md.append("")
            md += ["- " + n for n in self.notes]
            md.append("")

        md.append("## Comparison with the paper")
        md.append("")
        md.append("Ours ± one standard uncertainty (analyse's s^2 (J^T J)^-1); difference = (ours − paper) / paper.")
        md.append("")
        md.append("| quantity | ours | paper | difference |")
        md.append("|---|---|---|---|")
        for q, ours, paper, d, _ in self.comparison_rows():
            md.append("| %s | %s | %s | %s |" % (q, ours, paper, d))
        md.append("")
        srcs = []
        for k in ("eq7_soft", "eq7_stiff", "eq9", "eq11", "eq11_eq9", "master_dynamic", "master_constant"):
            f = self.fits.get(k)
            if f is None:
                continue
            if f.note:
                srcs.append("- %s: %s." % (f.label, f.note))
            if not f.ok:
                srcs.append("- %s: **failed**: %s" % (f.label, f.message))
        if srcs:
            md += srcs
            md.append("")

        md.append("## Trend checks")
        md.append("")
        mono = self.checks["monotonic"]
        md.append("### %s: %s" % (mono["status"], mono["statement"]))
        md.append("")
        if mono["status"] == "NOT EVALUATED":
            md.append("Not evaluated: %s." % mono["reason"])
        else:
            md.append("Adjacent Table I masses in falling order; a pair violates the trend when the lighter wall's "
                      "F_max exceeds the heavier one's by more than %s N." % fmt(mono["tolerance_N"]))
            md.append("")
            for g in mono["per_v0"]:
                v = g["violations"]
                line = "- v0 = %s m/s: %s, %d of %d adjacent pairs violate it" % (
                    g["v0_label"], "PASS" if not v and g["pairs"] >= 1 else "FAIL", len(v), g["pairs"])
                if v:
                    worst = max(v, key=lambda x: x["excess_N"])
                    line += ("; largest excess %s N (%+.1f %%) from %s kg (%s N) to %s kg (%s N); total excess %s N"
                             % (fmt(worst["excess_N"], 3), 100 * worst["excess_rel"], fm(worst["heavier_kg"]),
                                fmt(worst["F_heavier_N"]), fm(worst["lighter_kg"]), fmt(worst["F_lighter_N"]),
                                fmt(sum(x["excess_N"] for x in v), 3)))
                line += "; F_max %s N at %s kg → %s N at %s kg." % (fmt(g["F_heaviest_N"]), fm(g["M_heaviest_kg"]),
                                                                 fmt(g["F_lightest_N"]), fm(g["M_lightest_kg"]))
                if isfin(g["kendall_tau"]):
                    line += (" On average: Kendall's τ(M_w, F_max) = %.2f (one-sided p = %.2g that F_max rises with "
                             "M_w)" % (g["kendall_tau"], g["p_one_sided"]))
                    sl, he = g["slid"], g["held"]
                    if sl["n"] and he["n"]:
                        line += ("; walls that held in the release (Δx ≤ %g mm): %s ± %s N (%d), walls that slid: "
                                 "%s ± %s N (%d; mean ± sd)" % (SLID_M * 1e3, fmt(he["mean_N"]), fmt(he["sd_N"], 2),
                                                              he["n"], fmt(sl["mean_N"]), fmt(sl["sd_N"], 2), sl["n"]))
                    line += "."
                md.append(line)
        md.append("")
        ar = self.checks["alpha_rp"]
        md.append("### %s: %s" % (ar["status"], ar["statement"]))
        md.append("")
        if ar["per_radius"]:
            md.append("Eq. 7 fitted per projectile radius (fig12); criterion: %s." % ar["criterion"])
            md.append("")
            md.append("| r_p [mm] | points | α | a [N/(m/s)^α] | W* [N] | note |")
            md.append("|---|---|---|---|---|---|")
            for e in ar["per_radius"]:
                if e["ok"]:
                    md.append("| %g | %d | %s | %s | %s | %s |" % (e["r_p_m"] * 1e3, e["points"],
                                                                 pm(e["alpha"], e["alpha_sigma"]),
                                                                 pm(e["a"], e["a_sigma"]), fmt(e["W_star_N"]),
                                                                 e["note"]))
                else:
                    md.append("| %g | %d | failed | | | %s |" % (e["r_p_m"] * 1e3, e["points"], e["message"]))
            md.append("")
        if ar["status"] == "NOT EVALUATED":
            md.append("Not evaluated: %s." % ar["reason"])
        else:
            md.append("Weighted mean α = %s; χ² = %s for %d degrees of freedom, p = %s (PASS if p ≥ %g); the most "
                      "discrepant pair (%g mm, %g mm) differs by %s combined standard uncertainties; paper: α = 1.36 "
                      "for every r_p." % (
                          pm(ar["weighted_mean"], ar["weighted_mean_sigma"]), fmt(ar["chi2"], 3), ar["dof"],
                          fmt(ar["p_value"], 2), ALPHA_P_MIN, ar["worst_pair_m"][0] * 1e3, ar["worst_pair_m"][1] * 1e3,
                          fmt(ar["worst_pair_sigmas"], 3)))
        md.append("")

        md.append("## Figures")
        md.append("")
        for fig in self.figures:
            md.append("### " + fig.title)
            md.append("")
            md.append("Sweep: %s." % ", ".join(fig.sweeps))
            md.append("")
            if fig.ok:
                md.append("![%s](%s)" % (fig.title, fig.png))
                md.append("")
                md.append(fig.caption + (" " + fig.note[0].upper() + fig.note[1:] + "." if fig.note else ""))
            else:
                md.append("*Not produced*: %s." % (fig.note or "no data"))
            md.append("")

        md.append("## Fits (analyse)")
        md.append("")
        md.append("Input tables are in `fits/`, analyse's JSON beside them; the commands, re-runnable from `fits/`:")
        md.append("")
        for f in self.fits.values():
            md.append("**%s**: %s" % (f.label, "ok" if f.ok else "failed: " + (f.message or "not run")))
            md.append("")
            if f.commands:
                md.append("```")
                md += ["$ " + c for c in f.commands]
                if f.stdout:
                    md.append(f.stdout)
                md.append("```")
                md.append("")

        md.append("## Definitions")
        md.append("")
        md += [
            "- v is the projectile's speed at first contact (`v_impact_mps`); F_max is the maximum of F_base after "
            "first contact (`F_max_N`); Δx is the wall's maximum displacement (`dx_max_m`).",
            "- Fig. 10 plots (F_max − W*) / (a v^α) with a, α, W* of Eq. 7 fitted to the fig9 sweep (the Eq. 11 factor "
            "of Eq. 17), not F_max / (a v^α + W*) (analyse fit eq11 --eq7); Eq. 11 is fitted to that column.",
            "- Eqs. 10-13 use X0 = 0.1 m, Y0 = 0.16 m, A = X0 Z0 = 0.01 m², η = 0.21 1/kg, μ_eff K~ = μK at "
            "M_w = 3.49 kg (analyse's defaults). Eq. 13's curve in Fig. 10 uses the μK, Δx_0, ζ of the Eq. 11 fit.",
            "- The master curve (Eq. 17) is fitted to all table1 runs; Fig. 13 draws it at each panel's mean v.",
            "- Eq. 9 is fitted to the table1 runs at v0 = %s m/s." % (v0_label(self.eq9_v0) if self.eq9_v0 else "—"),
        ]
        md.append("")
        (self.out / "report.md").write_text("\n".join(md) + "\n")

        summary = {
            "generated": datetime.datetime.now().isoformat(timespec="seconds"),
            "sweep_out": str(self.sweep_out), "analyse": str(self.analyse.path),
            "counts": {s: {"done": len([r for r in self.runs if r["sweep"] == s]),
                           "not_done": len([r for r in self.failed if r["sweep"] == s])} for s in SWEEPS},
            "failed_runs": [{k: r[k] for k in ("sweep", "run", "status", "dir")} for r in self.failed],
            "paper": PAPER,
            "fits": {k: f.as_json() for k, f in self.fits.items()},
            "reference": self.reference,
            "checks": self.checks,
            "figures": {f.key: f.as_json() for f in self.figures},
            "notes": self.notes,
        }
        with open(self.out / "summary.json", "w") as fh:
            json.dump(_json_safe(summary), fh, indent=2)
        log("wrote %s and %s" % (self.out / "report.md", self.out / "summary.json"))

    def generate(self):
        self.out.mkdir(parents=True, exist_ok=True)
        self.load()
        self.plot = Plotter(self.args.gnuplot, self.out)
        self.fit_all()
        self.check_monotonic()
        self.check_alpha_rp()
        for f in (self.fig04, self.fig06, self.fig07, self.fig08, self.fig09, self.fig10, self.fig11, self.fig12,
                  self.fig13, self.fig_dx):
            f()
        self.write()
        made = [f.png for f in self.figures if f.ok]
        log("%d figures: %s" % (len(made), ", ".join(made)))


def _json_safe(x):
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {str(k): _json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_json_safe(v) for v in x]
    return x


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
    ap.add_argument("--dx", choices=["impact", "total"], default="impact",
                    help="Delta x of Eqs. 9-11: the wall's largest displacement during the impact (default), or its "
                         "displacement from X0 including the release (the container's width at the impact)")
    args = ap.parse_args(argv)
    if shutil.which(args.gnuplot) is None and not os.path.isfile(args.gnuplot):
        print("error: gnuplot not found: %s" % args.gnuplot, file=sys.stderr)
        return 2
    args.analyse = str(Path(args.analyse).resolve()) if args.analyse else None
    try:
        Report(args).generate()
    except InputError as e:
        print("error: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
