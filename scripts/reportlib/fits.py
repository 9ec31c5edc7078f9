"""The paper's laws fitted through analyse: Eq. 7 (soft, stiff, per projectile radius), Eq. 9, Eq. 11, Eq. 17."""
from .analyse import Analyse, Fit, write_csv
from .common import fmt, isfin, log, same_mass, v0_label
from .constants import ETA, STATIC_MASS


class Fits:
    """fit_all fills self.fits (and self.collapse, self.radius_fits, self.eq9_v0) from the loaded sweep."""

    def fit_all(self):
        fdir = self.out / "fits"
        fdir.mkdir(exist_ok=True)
        an = Analyse(self.args.analyse, fdir)
        if not an.available:
            self.notes.append("The analyse binary %s was not found: every fit is reported as failed." % an.path)
        self.analyse = an
        self._fit_eq7_soft_stiff(an)
        self._fit_eq9(an)
        self._fit_eq11(an)
        self._fit_master(an)
        self._fit_radii(an)

    def _fit_eq7_soft_stiff(self, an):
        """Eq. 7 of the soft grains (Fig. 9; table1 at the static mass if fig9 has too few points) and the stiff
        ones (Fig. 11)."""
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

    def _fit_eq9(self, an):
        """Eq. 9 on the reference velocity of table1."""
        fdir = an.workdir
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

    def _fit_eq11(self, an):
        """Eq. 11 on the collapse of Fig. 10: (F_max - W*) / (a v^alpha), Eq. 7 of the soft static wall; once with
        dx0 and zeta fitted, once held at Eq. 9's."""
        fdir = an.workdir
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

    def _fit_master(self, an):
        """Eq. 17, the master curve, on table1, with the dynamic K~ of Eq. 13 and with constant muK."""
        fdir = an.workdir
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

    def _fit_radii(self, an):
        """Eq. 7 per projectile radius (Fig. 12); W* held at the soft fit's when a radius has few speeds."""
        e7 = self.fits["eq7_soft"]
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
