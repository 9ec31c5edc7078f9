"""Fig. 4: side views of the bed before, during and after the impact, from a run's impact.data."""
from .common import fmt, fnum, isfin
from .inputs import InputError, log_clock_offset, read_summary, read_xballs, xballs_frame
from .plotting import gp_palette, gp_str


class SnapshotFigure:
    """fig04 and the choice of its three frames."""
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
            data, frames = read_xballs(path)
        except InputError as e:
            fig.note = "unreadable %s: %s" % (path, e)
            return
        if not frames:
            fig.note = "%s has no frames" % path
            return
        summ = read_summary(self.run_dir(src))
        times, choice, tc = self._snapshot_choice(fig, frames, summ)
        panels, vmax, ztop, xlo, xhi = self._snapshot_panels(data, frames, times, choice, tc)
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

    def _snapshot_choice(self, fig, frames, summ):
        """The three frames shown: before contact, nearest the peak and the last (else first, middle and last);
        returns the frames' times on the clock of t_contact_s, [(label, frame index)] and t_contact (nan if
        unusable)."""
        tc, tp = fnum(summ.get("t_contact_s")), fnum(summ.get("t_peak_s"))
        t0 = log_clock_offset(summ)  # .data frames carry the simulation clock; t_contact_s may count from the start
        times = [fr[0] - t0 for fr in frames]
        if isfin(tc) and times[0] < tc:
            ib = max(i for i, t in enumerate(times) if t < tc)
            tpk = tc + (tp if isfin(tp) else 0.0)
            id_ = min(range(len(times)), key=lambda i: (abs(times[i] - tpk), i == ib))
            choice = [("before", ib), ("during", id_), ("after", len(frames) - 1)]
            fig.note = "frames at t − t_c = %s ms (before contact), %s ms (nearest the peak at %s ms), %s ms " \
                       "(last)" % tuple(fmt((x - tc) * 1e3) for x in (times[ib], times[id_], tpk, times[-1]))
        else:
            choice = [("first", 0), ("middle", len(frames) // 2), ("last", len(frames) - 1)]
            tc = float("nan")
            fig.note = "no t_contact_s before the first frame: first, middle and last frames shown"
        return times, choice, tc

    def _snapshot_panels(self, data, frames, times, choice, tc):
        """Each chosen frame's grains and projectile as data files; the panels, the colour scale's top speed and
        the extent (z top, x range) over the three frames."""
        panels, vmax, ztop, xlo, xhi = [], 1e-6, 0.0, None, None
        for label, i in choice:
            bounds = frames[i][1]
            t = times[i]  # on the clock of t_contact_s
            grains, proj = xballs_frame(data, i)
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
        return panels, vmax, ztop, xlo, xhi
