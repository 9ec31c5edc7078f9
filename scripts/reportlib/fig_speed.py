"""The figures against the impact speed: Fig. 9 (Eq. 7), Fig. 11 (stiff beside soft grains) and Fig. 12 (per
projectile radius, the runs whose largest overlap passes 5 % and 10 % of a grain's radius marked, and each radius's
alpha tested against the 5 mm projectile's)."""
import math

from .common import fmt, isfin, pm, same_mass
from .constants import PAPER, SERIES, STATIC_MASS
from .laws import eq7
from .plotting import gp_str
from .stats import chi2_survival

OVERLAP_MARKS = (0.05, 0.10)  # a linear spring-dashpot is fair up to a few % of a radius (docs/speed-accuracy.md)
REFERENCE_RADIUS = 0.005  # the paper's projectile [m]


def alpha_vs_reference(fits):
    """Each radius's alpha against the reference radius's: per radius d = alpha - alpha_ref, z = d / hypot(sigma,
    sigma_ref) and its two-sided normal p-value; jointly chi^2 = d^T C^-1 d with C = diag(sigma_i^2) + sigma_ref^2
    (the deviations share alpha_ref), len(d) degrees of freedom (C^-1 by Sherman-Morrison). fits: [(r_p, alpha,
    sigma)]. None without the reference radius or another radius."""
    ref = [f for f in fits if abs(f[0] - REFERENCE_RADIUS) < 1e-9]
    others = [f for f in fits if abs(f[0] - REFERENCE_RADIUS) >= 1e-9]
    if not ref or not others:
        return None
    _, a0, s0 = ref[0]
    per = []
    for rp, a, s in others:
        d, sd = a - a0, math.hypot(s, s0)
        per.append(dict(r_p_m=rp, d=d, sigma=sd, z=d / sd, p=math.erfc(abs(d / sd) / math.sqrt(2))))
    u = [e["d"] / s ** 2 for e, (_, _, s) in zip(per, others)]  # D^-1 d
    q = sum(1 / s ** 2 for _, _, s in others)
    chi2 = sum(e["d"] * ui for e, ui in zip(per, u)) - s0 ** 2 * sum(u) ** 2 / (1 + s0 ** 2 * q)
    return dict(alpha_ref=a0, sigma_ref=s0, per_radius=per, chi2=chi2, dof=len(per), p=chi2_survival(chi2, len(per)))


class SpeedFigures:
    """fig09, fig11 and fig12."""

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
        plots, allx, failed, marked, good = [], [], [], [[] for _ in OVERLAP_MARKS], []
        for k, (rp, f, rows) in enumerate(self.radius_fits):
            if not f.ok:
                failed.append("%g mm: %s" % (rp * 1e3, f.message))
                continue
            if isfin(f.get("alpha")) and isfin(f.get("alpha_sigma")) and f.get("alpha_sigma") > 0:
                good.append((rp, f.get("alpha"), f.get("alpha_sigma")))
            pts = []
            for r in rows:
                y = (r["F_max_N"] - f.get("W_star_N")) / f.get("a")
                x = self.speed(r) ** aref
                if y > 0 and x > 0:
                    pts.append((x, y))
                    for m, lim in zip(marked, OVERLAP_MARKS):
                        if isfin(r.get("max_overlap_ratio")) and r["max_overlap_ratio"] > lim:
                            m.append((x, y))
            if not pts:
                continue
            allx += [x for x, _ in pts]
            d = self.plot.data("fig12_r%gmm.dat" % (rp * 1e3), sorted(pts))
            plots.append("%s using 1:2 with points pt %d ps 1.5 lw 1.5 lc rgb '%s' title %s" % (
                gp_str(d), [3, 6, 8, 4, 10, 12, 14][k % 7], SERIES[k % len(SERIES)], gp_str("r_p = %g mm (α = %s)" % (rp * 1e3, fmt(f.get("alpha"), 3)))))
        if not plots:
            fig.note = "no radius with a successful Eq. 7 fit" + (": " + "; ".join(failed) if failed else "")
            return
        for m, lim, (pt, ps, col) in zip(marked, OVERLAP_MARKS, ((6, 2.8, "gray50"), (4, 3.6, "black"))):
            if m:
                d = self.plot.data("fig12_overlap%g.dat" % (lim * 100), sorted(m))
                plots.append("%s using 1:2 with points pt %d ps %g lw 1 lc rgb '%s' title %s" % (
                    gp_str(d), pt, ps, col, gp_str("largest overlap > %g %% of a grain radius" % (lim * 100))))
        lo, hi = min(allx) / 1.5, max(allx) * 1.5
        s = ["set logscale xy", "set xlabel 'v^{α}  (α = %s, %s)'" % (fmt(aref, 3), src.replace("'", "")),
             "set ylabel '(F_{base}^{max} − W^*) / a'", "set key top left", "set xrange [%g:%g]" % (lo, hi),
             "plot " + ", ".join(plots + ["x with lines lw 2 lc rgb 'black' title 'y = x'"])]
        if failed:
            fig.note = "radii without a fit: " + "; ".join(failed)
        n5, n10 = (len(m) for m in marked)
        cmp = alpha_vs_reference(good)
        if cmp:
            per = ["%g mm %s (%+.2f σ, p = %s)" % (e["r_p_m"] * 1e3, pm(e["d"], e["sigma"], 3), e["z"], fmt(e["p"], 2))
                   for e in cmp["per_radius"]]
            text = " α against the 5 mm projectile's (%s): %s; jointly χ² = %s for %d degrees of freedom, p = %s." % (
                pm(cmp["alpha_ref"], cmp["sigma_ref"]), "; ".join(per), fmt(cmp["chi2"], 3), cmp["dof"],
                fmt(cmp["p"], 2))
        else:
            text = " α not compared with the 5 mm projectile's: %s." % (
                "no 5 mm fit with an uncertainty" if len(good) else "no fit with an uncertainty")
        self.alpha_vs_reference = cmp
        fig.caption = ("Per projectile radius, F_max minus that radius's W*, divided by its a (Eq. 7 fitted per "
                       "radius), against v^α with the reference α (%s). Points of a radius lie on a line of slope "
                       "α(r_p)/α; y = x is α independent of r_p. Ringed: runs whose largest overlap "
                       "(max_overlap_ratio) passes 5 %% (grey, %d runs) and 10 %% (black squares, %d runs) of a grain's "
                       "radius, where a linear spring-dashpot is no longer a fair contact model.%s"
                       % (src, n5, n10, text))
        self.render(fig, "\n".join(s))
