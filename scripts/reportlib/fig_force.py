"""The F_base(t) figures from each run's impact.log: Fig. 6 (the reference case) and Fig. 7 (every mass, one
panel per v0)."""
import bisect

from .common import fm, fmt, fnum, isfin, v0_label
from .constants import PAPER
from .inputs import InputError, contact_time, read_log, read_summary
from .plotting import decimate, gp_str, rainbow


class ForceFigures:
    """fig06, fig07 and the F_base(t) data files they plot."""

    def log_series(self, r, tag, t_from=None):
        """The run's F_base(t - t_contact) in ms, decimated, as a data file; (path, t_contact, note) or None."""
        p = self.run_dir(r) / "impact.log"
        if not p.exists():
            return None
        try:
            lg = read_log(p)
        except InputError as e:
            self.notes.append("Unreadable %s." % e)  # the reader's message names the file and the line
            return None
        tc, note = contact_time(read_summary(self.run_dir(r)), lg)
        t = ((lg["time"] - tc) * 1e3).tolist()
        f = lg["F_base"].tolist()
        if t_from is not None:
            i0 = bisect.bisect_left(t, t_from)
            t, f = t[i0:], f[i0:]
        pts = decimate(t, f, self.args.max_log_points)
        return self.plot.data("log_%s.dat" % tag, pts, "t - t_contact [ms], F_base [N]"), tc, note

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
