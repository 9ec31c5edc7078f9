"""The ensemble figure (in the style of the paper's Figs. 7-8): mean F_max and its standard error against M_w, one
series per v0, every run faint behind."""
import math

from .common import fmt, isfin, v0_key
from .constants import SERIES
from .plotting import gp_str


class EnsembleFigure:
    """fig_ensemble, drawn only when results.csv has ensemble rows."""

    def fig_ensemble(self):
        res = self.checks.get("ensemble")
        if not res:
            return
        fig = self.figure("ensemble", "F_max vs M_w over fills and impact points (ensemble), one series per v0",
                          "fig_ensemble_fmax_vs_mass.png", ["ensemble"])
        fills = sorted({r["fill_seed"] for r in self.sweep["ensemble"] if isfin(r["fill_seed"])})
        offsets = sorted({r["offset_y_m"] for r in self.sweep["ensemble"] if isfin(r["offset_y_m"])})
        s = ["set logscale x", "set xtics (0.25, 0.5, 1, 2, 3.5)", "set mxtics 10", "set xlabel 'M_w [kg]'",
             "set ylabel 'F_{base}^{max} [N]'", "set key top left", "set bars small"]
        plots, ms = [], []
        for k, g in enumerate(res["per_v0"]):
            col = SERIES[k % len(SERIES)]
            runs = []
            for r in self.sweep["ensemble"]:
                if v0_key(r["v0_mps"]) != g["v0_mps"]:
                    continue
                # spread apart along M_w (a few %) by fill and impact point, so that the runs of one mass show
                i = fills.index(r["fill_seed"]) if r["fill_seed"] in fills else 0
                j = offsets.index(r["offset_y_m"]) if r["offset_y_m"] in offsets else 0
                shift = 0.025 * (i - (len(fills) - 1) / 2) + 0.008 * (j - (len(offsets) - 1) / 2)
                runs.append((r["wall_mass_kg"] * math.exp(shift), r["F_max_N"]))
            ms += [m["wall_mass_kg"] for m in g["masses"]]
            d = self.plot.data("ensemble_runs_v%s.dat" % fmt(g["v0_mps"], 4), sorted(runs), "M_w (spread) F_max")
            plots.append("%s using 1:2 with points pt 7 ps 0.6 lc rgb '#b0%s' notitle" % (gp_str(d), col[1:]))
            mean = self.plot.data("ensemble_mean_v%s.dat" % fmt(g["v0_mps"], 4),
                                  [(m["wall_mass_kg"], m["mean_N"], m["se_N"] if isfin(m["se_N"]) else 0.0)
                                   for m in sorted(g["masses"], key=lambda m: m["wall_mass_kg"])],
                                  "M_w mean_F_max se")
            plots.append("%s using 1:2:3 with yerrorlines pt 7 ps 1.3 lw 2 lc rgb '%s' title %s" % (
                gp_str(mean), col, gp_str("v_0 = %s m/s: mean ± s.e. (%d runs)" % (fmt(g["v0_mps"]), g["runs"]))))
        s.append("set xrange [%g:%g]" % (min(ms) / 1.25, max(ms) * 1.25))
        s.append("plot " + ", ".join(plots))
        fig.caption = ("Mean maximum base force of the ensemble runs against the wall mass, one series per v0, with "
                       "the standard error of each mass's mean (from its release means, one per fill); every run "
                       "faint behind, spread by a few %% along M_w by fill and impact point (%d fills, %d points)."
                       % (len(fills), len(offsets)))
        self.render(fig, "\n".join(s))
