"""The trend checks: F_max falls monotonically as M_w falls (per v0), and alpha does not depend on r_p."""
import math

from .common import isfin, log, v0_label
from .constants import ALPHA_P_MIN, SLID_M
from .stats import chi2_survival, kendall, mean_sd


class TrendChecks:
    """Fills self.checks from the loaded sweep and the fits."""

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
