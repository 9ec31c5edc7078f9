"""report.md: the runs and their wall-clock budget, our values beside the paper's, the trend checks, the figures, the
fits' commands and the definitions."""
import datetime
import json
import math
import os
from pathlib import Path

from .common import fm, fmt, isfin, pm, rel, v0_label
from .constants import ALPHA_P_MIN, PAPER, SLID_M


class MarkdownReport:
    """write_markdown: report.md, one method per section."""

    def comparison_rows(self):
        rows = []

        def add(quantity, fit, key, paper, sigma_key=None, paper_note=""):
            if fit is None or not fit.ok:
                ours = "failed" if fit is not None and fit.commands else "—"
                rows.append((quantity, ours, paper_note or fmt(paper), "n/a", None))
                return
            v = fit.get(key)
            s = fit.get(sigma_key if sigma_key else key + "_sigma")
            if isfin(v) and isfin(s) and abs(s) > abs(v):
                # a degenerate fit (its standard error beyond the value): no value to set beside the paper's
                rows.append((quantity, "undetermined (%s)" % pm(v, s), paper_note or fmt(paper), "n/a", None))
                return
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
        """The budget by part: the fills and releases of the sweep directory (their fill.json / release.json) and the
        done impacts of each sweep (results.csv), in core-seconds (a run's wall-clock times its threads; a run
        resumed after a kill records only its last part); each part's span of wall-clock (from its first run's start
        to its last run's end, a run ending when its result file was written), and the sweep's own wall-clock
        (sweep.json: the sum of its invocations)."""
        def run(path, wall, threads):
            """(core-seconds, start, end) of a run whose result file is path, or None."""
            if not (isinstance(wall, (int, float)) and math.isfinite(wall)):
                return None
            n = threads if isinstance(threads, (int, float)) and threads >= 1 else 1
            try:
                end = os.path.getmtime(path)
            except OSError:
                end = float("nan")
            return float(wall) * n, end - float(wall), end

        parts = []
        for kind, result in (("fill", "fill.json"), ("release", "release.json")):
            runs = []
            for p in sorted((self.sweep_out / (kind + "s")).glob("*/" + result)):
                try:
                    j = json.load(open(p))
                except (OSError, ValueError):
                    continue
                runs.append(run(p, j.get("wall_s"), j.get("input_threads", 1)))
            parts.append((kind + "s", [r for r in runs if r]))
        for s in self.sweeps_listed:
            runs = [run(self.sweep_out / r["dir"] / "summary.json", r["wall_s"], r.get("threads"))
                    for r in self.runs if r["sweep"] == s and isfin(r["wall_s"])]
            parts.append(("impacts, " + s, [r for r in runs if r]))
        parts = [(name, t) for name, t in parts if t]
        if not parts:
            return []
        md = ["Budget (core-seconds: a run's wall-clock times its threads; a resumed run counts only its last part; "
              "span: from the part's first start to its last end, the parts overlapping in time):", "",
              "| part | runs | per run: min / median / max | sum | span of wall-clock |", "|---|---|---|---|---|"]
        total = 0.0
        for name, runs in parts:
            t = sorted(r[0] for r in runs)
            total += sum(t)
            span = max(r[2] for r in runs) - min(r[1] for r in runs)
            md.append("| %s | %d | %.0f / %.0f / %.0f core-s | %.0f core-s (%.2f core-h) | %s |" % (
                name, len(t), t[0], t[len(t) // 2], t[-1], sum(t), sum(t) / 3600,
                "%.0f s" % span if math.isfinite(span) else "—"))
        md.append("| all | %d | | %.0f core-s (%.2f core-h) | |" % (sum(len(t) for _, t in parts), total,
                                                                    total / 3600))
        md.append("")
        md += self.sweep_wall_clock()
        return md

    def sweep_wall_clock(self):
        """The sweep's wall-clock from its record (sweep.json), or a line saying it has none."""
        try:
            inv = json.load(open(self.sweep_out / "sweep.json")).get("invocations", [])
        except (OSError, ValueError):
            return ["The sweep's wall-clock is not recorded (no sweep.json).", ""]
        wall = sum(max(0.0, i.get("end", 0) - i.get("start", 0)) for i in inv)
        jobs = sorted({(i.get("jobs"), i.get("threads")) for i in inv})
        how = ", ".join("%s jobs x %s threads" % j for j in jobs)
        return ["Wall-clock of the sweep: %.0f s (%.2f h) in %d invocation%s (%s)." % (
            wall, wall / 3600, len(inv), "" if len(inv) == 1 else "s", how), ""]

    def write_markdown(self):
        """report.md: the title and sources, the runs, the comparison with the paper, the trend checks, the figures,
        the fits' commands and the definitions."""
        md = self._md_head()
        md += self._md_runs()
        md += self._md_comparison()
        md += ["## Trend checks", ""]
        md += self._md_monotonic()
        md += self._md_alpha_rp()
        md += self.md_ensemble() if hasattr(self, "md_ensemble") else []
        md += self._md_figures()
        md += self._md_fits()
        md += self._md_definitions()
        (self.out / "report.md").write_text("\n".join(md) + "\n")

    def _md_head(self):
        """The title, what the report was made from, and the preamble."""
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
        return md

    def _md_runs(self):
        """The runs by sweep, the wall-clock budget, the runs not done, the missing masses, the notes."""
        md = []
        md.append("## Runs")
        md.append("")
        md.append("| sweep | done | not done | expected | wall-clock (sum) | max overlap ratio | max abs(energy error) |")
        md.append("|---|---|---|---|---|---|---|")
        expected = {"table1": len(self.masses) * 4 if self.masses else None}
        for s in self.sweeps_listed:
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
        return md

    def _md_comparison(self):
        """Our fitted values beside the paper's, and the notes and failures of the fits."""
        md = []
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
        return md

    def _md_monotonic(self):
        """The monotonic F_max(M_w) check, per v0."""
        md = []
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
        return md

    def _md_alpha_rp(self):
        """The alpha(r_p) check: Eq. 7 per projectile radius and the consistency of the alphas."""
        md = []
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
        return md

    def _md_figures(self):
        """Each figure with its sweeps and caption, or why it was not produced."""
        md = []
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
        return md

    def _md_fits(self):
        """Each fit's status, its analyse commands and their output."""
        md = []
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
        return md

    def _md_definitions(self):
        """What the report's quantities are and which runs each fit uses."""
        md = []
        md.append("## Definitions")
        md.append("")
        md += [
            "- v is the projectile's speed at first contact (`v_impact_mps`); F_max is the maximum of F_base after "
            "first contact (`F_max_N`); Δx of Eqs. 9-11 is %s." % (
                "the wall's largest displacement during the impact alone (`dx_max_m`; `--dx impact`)"
                if self.args.dx == "impact" else
                "the wall's displacement from X0 at the impact, the container's width change of Eq. 10: its slide in "
                "the release (`dx_release_m`) plus its largest displacement during the impact (`dx_max_m`); "
                "`--dx impact` takes the impact's alone"),
            "- Fig. 10 plots (F_max − W*) / (a v^α) with a, α, W* of Eq. 7 fitted to the fig9 sweep (the Eq. 11 factor "
            "of Eq. 17), not F_max / (a v^α + W*) (analyse fit eq11 --eq7); Eq. 11 is fitted to that column.",
            "- Eqs. 10-13 use X0 = 0.1 m, Y0 = 0.16 m, A = X0 Z0 = 0.01 m², η = 0.21 1/kg, μ_eff K~ = μK at "
            "M_w = 3.49 kg (analyse's defaults). Eq. 13's curve in Fig. 10 uses the μK, Δx_0, ζ of the Eq. 11 fit.",
            "- The master curve (Eq. 17) is fitted to all table1 runs; Fig. 13 draws it at each panel's mean v.",
            "- Eq. 9 is fitted to the table1 runs at v0 = %s m/s." % (v0_label(self.eq9_v0) if self.eq9_v0 else "—"),
        ]
        md.append("")
        return md
