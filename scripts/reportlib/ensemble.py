"""The ensemble sweep (drivers/sweep.py ensemble): F_max against M_w over several fills (fill_seed), each released
once per mass and hit at several points (offset_y_m), at each v0. Per mass: n, the mean and its standard error, the
bed-to-bed scatter, the wall's slide at release; per v0: the trend's significance and size, and each mass paired
with the heaviest on the same fill and point.

The runs are nested: the points of one release share its bed, so they are not independent samples of the
mass's F_max. The unit of the mass effect is the release (one fill at one mass): the tests that respect the nesting
use the release means (the mean over its points), and the standard error of a mass's mean is that of its release
means, sd / sqrt(number of releases). Kendall's tau over all runs is given as well; its p-value treats the points as
independent and is too small when the releases differ more than their points do.

The paired comparison: a wall that does not slide at release leaves the fill's bed as it was, so the same fill hit
at the same point with the heaviest wall differs only by the wall's mobility during the impact. The difference
F_max(M_w) - F_max(heaviest) per (fill, point) cancels the bed-to-bed scatter; its standard error is that of the
per-fill means of the differences (the points of one fill share its bed).
"""
import math

from .analyse import write_csv
from .common import fm, fmt, isfin, log, v0_key
from .stats import kendall, least_squares, mean_sd, student_t_sf

P_TREND = 0.05  # the blocked regression's two-sided p below which the report calls the trend significant


def _fill(r):
    return r["fill_seed"] if isfin(r.get("fill_seed")) else float("nan")


class EnsembleAnalysis:
    """check_ensemble fills self.checks["ensemble"] (None without ensemble rows) and writes REPORT_DIR/ensemble.csv."""

    def check_ensemble(self):
        rows = self.sweep.get("ensemble", [])
        if not rows:
            self.checks["ensemble"] = None
            return
        groups = {}
        for r in rows:
            groups.setdefault(v0_key(r["v0_mps"]), []).append(r)
        res = {"criterion": "blocked regression of the release means on M_w (fill as a block): the trend is "
                            "significant when its slope's two-sided p < %g" % P_TREND, "per_v0": []}
        for v0 in sorted(groups, reverse=True):
            res["per_v0"].append(self._ensemble_v0(v0, groups[v0]))
        self.checks["ensemble"] = res
        self._ensemble_csv(res)
        log("ensemble: %s" % "; ".join("v0 = %s m/s: %s" % (fmt(g["v0_mps"]), g["verdict"]) for g in res["per_v0"]))

    def _ensemble_v0(self, v0, rows):
        """The statistics of one v0's runs."""
        by_mass = {}
        for r in rows:
            by_mass.setdefault(round(r["wall_mass_kg"], 6), []).append(r)
        masses, releases = [], []  # releases: (fill, mass, mean F_max of its points, points)
        for m in sorted(by_mass, reverse=True):
            runs = by_mass[m]
            per_fill = {}
            for r in runs:
                per_fill.setdefault(_fill(r), []).append(r["F_max_N"])
            rel = [(f, sum(v) / len(v), len(v)) for f, v in sorted(per_fill.items(), key=lambda kv: str(kv[0]))]
            releases += [(f, m, mu, n) for f, mu, n in rel]
            mean_runs, sd_runs = mean_sd([r["F_max_N"] for r in runs])
            mean_rel, sd_fills = mean_sd([mu for _, mu, _ in rel])
            # the scatter between the points of one release, pooled over the releases of this mass
            ss = sum(sum((x - sum(v) / len(v)) ** 2 for x in v) for v in per_fill.values())
            dof = sum(len(v) - 1 for v in per_fill.values())
            slide = [r["dx_release_m"] for r in runs if isfin(r.get("dx_release_m"))]
            masses.append({"wall_mass_kg": m, "n_runs": len(runs), "n_fills": len(rel), "mean_N": mean_runs,
                           "dx_release_m": sum(slide) / len(slide) if slide else float("nan"),
                           "sd_runs_N": sd_runs, "mean_of_releases_N": mean_rel, "sd_between_fills_N": sd_fills,
                           "se_N": sd_fills / math.sqrt(len(rel)) if len(rel) > 1 else float("nan"),
                           "sd_within_release_N": math.sqrt(ss / dof) if dof > 0 else float("nan")})
        g = {"v0_mps": v0, "runs": len(rows), "releases": len(releases), "fills": len({str(f) for f, *_ in releases}),
             "masses": masses}
        self._paired(masses, by_mass)
        g["kendall_runs"] = dict(zip(("tau", "p_rise"), kendall([r["wall_mass_kg"] for r in rows],
                                                                 [r["F_max_N"] for r in rows])))
        g["kendall_releases"] = dict(zip(("tau", "p_rise"), kendall([m for _, m, _, _ in releases],
                                                                     [mu for _, _, mu, _ in releases])))
        g["regression"] = self._blocked_regression(releases)
        # the size: the lightest against the heaviest mass, beside the bed-to-bed scatter (the sd between the fills
        # at one mass, pooled over the masses: the root of the mean variance, weighted by its degrees of freedom)
        heavy, light = masses[0], masses[-1]
        var = [(mm["n_fills"] - 1, mm["sd_between_fills_N"] ** 2) for mm in masses if mm["n_fills"] > 1]
        pooled = math.sqrt(sum(d * v for d, v in var) / sum(d for d, _ in var)) if var else float("nan")
        diff = light["mean_N"] - heavy["mean_N"]
        se = math.hypot(light["se_N"], heavy["se_N"])
        g["effect"] = {"M_light_kg": light["wall_mass_kg"], "M_heavy_kg": heavy["wall_mass_kg"],
                       "F_light_N": light["mean_N"], "F_heavy_N": heavy["mean_N"], "diff_N": diff, "diff_se_N": se,
                       "sd_between_fills_N": pooled,
                       "diff_over_sd": diff / pooled if isfin(pooled) and pooled > 0 else float("nan")}
        reg = g["regression"]
        if reg is None or not isfin(reg["p_two_sided"]):
            g["verdict"] = "not evaluated"
        elif reg["p_two_sided"] < P_TREND:
            g["verdict"] = "F_max rises with M_w" if reg["slope_N_per_kg"] > 0 else "F_max falls with M_w"
        else:
            g["verdict"] = "no significant trend"
        return g

    @staticmethod
    def _paired(masses, by_mass):
        """Each mass's F_max minus the heaviest mass's on the same fill and impact point: the mean difference, its
        standard error from the per-fill means of the differences, the pairs and how many are negative."""
        key = lambda r: (str(_fill(r)), round(r["offset_y_m"], 9) if isfin(r.get("offset_y_m")) else 0.0)
        heavy = {key(r): r["F_max_N"] for r in by_mass[masses[0]["wall_mass_kg"]]}
        for mm in masses:
            d = [(key(r)[0], r["F_max_N"] - heavy[key(r)]) for r in by_mass[mm["wall_mass_kg"]] if key(r) in heavy]
            per_fill = {}
            for f, x in d:
                per_fill.setdefault(f, []).append(x)
            means = [sum(v) / len(v) for v in per_fill.values()]
            _, sd = mean_sd(means)
            mm["paired"] = {"pairs": len(d), "negative": sum(1 for _, x in d if x < 0),
                            "diff_N": sum(x for _, x in d) / len(d) if d else float("nan"),
                            "diff_se_N": sd / math.sqrt(len(means)) if len(means) > 1 else float("nan"),
                            "rel": (sum(x for _, x in d) / len(d)) / (sum(heavy.values()) / len(heavy))
                            if d else float("nan")}

    @staticmethod
    def _blocked_regression(releases):
        """F = b0 + b_fill + slope M_w on the release means (one indicator per fill but the first); the slope, its
        standard error, t and p (Student's t with n - 1 - fills' indicators - 1 degrees of freedom)."""
        fills = sorted({str(f) for f, *_ in releases})
        X = [[1.0, m] + [1.0 if str(f) == b else 0.0 for b in fills[1:]] for f, m, _, _ in releases]
        y = [mu for _, _, mu, _ in releases]
        fit = least_squares(X, y)
        if fit is None:
            return None
        b, cov, dof, s = fit
        se = math.sqrt(cov[1][1])
        t = b[1] / se if se > 0 else float("nan")
        p1 = student_t_sf(t, dof)
        return {"slope_N_per_kg": b[1], "slope_se_N_per_kg": se, "t": t, "dof": dof, "residual_sd_N": s,
                "points": len(y), "blocks": len(fills), "p_rise": p1,
                "p_two_sided": min(1.0, 2 * min(p1, 1 - p1)) if isfin(p1) else float("nan")}

    def _ensemble_csv(self, res):
        rows = []
        for g in res["per_v0"]:
            for m in g["masses"]:
                pr = m["paired"]
                rows.append([float(g["v0_mps"]), m["wall_mass_kg"], m["n_runs"], m["n_fills"], m["mean_N"], m["se_N"],
                             m["sd_between_fills_N"], m["sd_within_release_N"], m["sd_runs_N"], m["dx_release_m"],
                             pr["diff_N"], pr["diff_se_N"], pr["pairs"], pr["negative"]])
        write_csv(self.out / "ensemble.csv", ["v0_mps", "wall_mass_kg", "n_runs", "n_fills", "mean_F_max_N",
                                              "se_N", "sd_between_fills_N", "sd_within_release_N", "sd_runs_N",
                                              "dx_release_m", "paired_diff_N", "paired_diff_se_N", "pairs",
                                              "pairs_negative"],
                  [["" if isinstance(x, float) and not math.isfinite(x) else x for x in r] for r in rows])

    def md_ensemble(self):
        """report.md's section on the ensemble sweep (nothing without ensemble rows)."""
        res = self.checks.get("ensemble")
        if not res:
            return []
        md = ["### Ensemble: F_max against M_w over fills and impact points", ""]
        md.append("Each fill (`fill_seed`) is released once per wall mass and the released bed hit at several points "
                  "(`offset_y_m`); a mass's mean is over all its runs, its standard error (s.e.) that of its release "
                  "means (sd between fills / √fills), since the points of one release share its bed. Table: "
                  "`ensemble.csv`.")
        md.append("")
        md.append("| v0 [m/s] | M_w [kg] | slide at release [m] | n (runs) | fills | mean F_max [N] | s.e. [N] | "
                  "sd between fills [N] | sd within a release [N] | paired with the heaviest [N] | pairs < 0 |")
        md.append("|---|---|---|---|---|---|---|---|---|---|---|")
        for g in res["per_v0"]:
            for m in g["masses"]:
                pr = m["paired"]
                md.append("| %s | %s | %s | %d | %d | %s | %s | %s | %s | %s | %d of %d |" % (
                    fmt(g["v0_mps"]), fm(m["wall_mass_kg"]), fmt(m["dx_release_m"], 3), m["n_runs"], m["n_fills"],
                    fmt(m["mean_N"]), fmt(m["se_N"], 2), fmt(m["sd_between_fills_N"], 2),
                    fmt(m["sd_within_release_N"], 2), _pm(pr["diff_N"], pr["diff_se_N"]), pr["negative"],
                    pr["pairs"]))
        md.append("")
        md.append("Paired with the heaviest: F_max(M_w) − F_max(%s kg) on the same fill and impact point, the mean over "
                  "the pairs ± the standard error of its per-fill means. Where the wall does not slide at release the "
                  "bed is the fill's own and the difference is the wall's mobility during the impact alone; where it "
                  "slides, the bed itself has changed." % fm(res["per_v0"][0]["masses"][0]["wall_mass_kg"]))
        md.append("")
        md.append("The trend per v0 (criterion: %s):" % res["criterion"])
        md.append("")
        for g in res["per_v0"]:
            reg, kr, kl, e = g["regression"], g["kendall_runs"], g["kendall_releases"], g["effect"]
            line = "- v0 = %s m/s: **%s**" % (fmt(g["v0_mps"]), g["verdict"])
            if reg:
                line += ("; slope %s N/kg (t = %s, %d dof, two-sided p = %s; %d release means, %d fill%s as blocks)"
                         % (_pm(reg["slope_N_per_kg"], reg["slope_se_N_per_kg"]), fmt(reg["t"], 3), reg["dof"],
                            fmt(reg["p_two_sided"], 2), reg["points"], reg["blocks"],
                            "" if reg["blocks"] == 1 else "s"))
            line += (". Kendall's τ(M_w, F_max) over the %d release means = %s (one-sided p = %s that F_max rises with "
                     "M_w); over all %d runs = %s (p = %s, the points taken as independent)" % (
                         g["releases"], fmt(kl["tau"], 2), fmt(kl["p_rise"], 2), g["runs"], fmt(kr["tau"], 2),
                         fmt(kr["p_rise"], 2)))
            line += ". Size: F_max(%s kg) − F_max(%s kg) = %s N" % (fm(e["M_light_kg"]), fm(e["M_heavy_kg"]),
                                                                _pm(e["diff_N"], e["diff_se_N"]))
            if isfin(e["sd_between_fills_N"]):
                line += (", against a bed-to-bed scatter (sd between fills at one mass, pooled) of %s N: %s sd" % (
                    fmt(e["sd_between_fills_N"], 3), fmt(e["diff_over_sd"], 2)))
            else:
                line += " (no mass with two fills: no bed-to-bed scatter)"
            line += "."
            md.append(line)
        md.append("")
        return md


def _pm(v, s):
    return fmt(v, 3) + ("" if not isfin(s) else " ± " + fmt(s, 2))
