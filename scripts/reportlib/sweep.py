"""The sweep's runs as the report uses them: results.csv's done rows by sweep, Table I's masses and their colour
rank, the table1 runs by v0, the reference run of Fig. 6."""
import math

from .common import fmt, isfin, log, same_mass, v0_key
from .constants import OPTIONAL_SWEEPS, REPO, STATIC_MASS, SWEEPS
from .inputs import InputError, read_masses, read_results


class SweepData:
    """Loads the runs (load) and looks them up; the first step of Report.generate."""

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
        unknown = sorted({r["sweep"] for r in self.runs} - set(SWEEPS) - set(OPTIONAL_SWEEPS))
        if unknown:
            self.notes.append("Rows of unknown sweeps were ignored: %s." % ", ".join(unknown))
        if self.duplicates:
            self.notes.append("%d duplicate done rows: the last one of each counts." % self.duplicates)
        self.sweep = {s: [r for r in self.runs if r["sweep"] == s and isfin(r["F_max_N"])]
                      for s in SWEEPS + OPTIONAL_SWEEPS}
        # the sweeps of the tables: the paper's always, the optional ones when results.csv has rows of them
        self.sweeps_listed = SWEEPS + [s for s in OPTIONAL_SWEEPS if any(r["sweep"] == s for r in self.all_runs)]
        for s in self.sweeps_listed:
            nofmax = [r for r in self.runs if r["sweep"] == s and not isfin(r["F_max_N"])]
            if nofmax:
                self.notes.append("%s: %d done rows without F_max_N were ignored." % (s, len(nofmax)))
        masses_csv = self.args.masses or str(REPO / "data" / "table1-masses.csv")
        self.masses, self.masses_source = read_masses(masses_csv, self.runs)
        self.mass_rank = {}
        for i, m in enumerate(self.masses):
            self.mass_rank[m] = i / max(1, len(self.masses) - 1)
        if self.args.dx == "total":
            norel = [r for r in self.sweep["table1"] if not isfin(r["dx_release_m"])]
            if norel:
                self.notes.append("%d of %d table1 runs have no dx_release_m (results.csv without the release's "
                                  "displacement): their Δx is the impact's alone." % (len(norel),
                                                                                       len(self.sweep["table1"])))
        for s in self.sweeps_listed:
            d = len(self.sweep[s])
            f = len([r for r in self.failed if r["sweep"] == s])
            log("sweep %-6s: %d done, %d not done" % (s, d, f))
            if d == 0 and s in SWEEPS:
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

    def dx_key(self):
        return "dx_max_m" if self.args.dx == "impact" else "dx_total_m"
