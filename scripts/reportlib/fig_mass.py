"""The figures against the wall mass: Fig. 8 (F_max), Fig. 10 (the collapse with Eqs. 11 and 13), Fig. 13
(the master curve, Eq. 17) and Delta x with Eq. 9."""
import math

from .common import fmt, isfin, logspace, v0_key, v0_label
from .constants import ETA, PAPER, SERIES
from .laws import janssen_constant, janssen_dynamic
from .plotting import gp_palette, gp_str


class MassFigures:
    """fig08, fig10, fig13 and fig_dx."""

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
        what = ("The movable wall's maximum displacement during the impact alone (`--dx impact`)"
                if self.args.dx == "impact" else
                "The movable wall's largest displacement from X_0, its release's and the impact's together (Eq. 10's "
                "width change; `--dx impact` takes the impact's alone)")
        fig.caption = ("%s against its mass, each v0, with the Eq. 9 fit to the v0 = %s m/s runs (paper: Δx_0 = "
                       "29.8 m, ζ = 102.3)." % (what, v0_label(self.eq9_v0)))
        self.render(fig, "\n".join(s))
