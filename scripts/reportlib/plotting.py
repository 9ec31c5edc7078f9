"""gnuplot: colours and quoting, the data files and scripts of a figure, its rendering to PNG, and the record of each
figure (title, file, caption, note) for the report."""
import math
import subprocess
from pathlib import Path

from .common import isfin, log
from .constants import PALETTE


def rainbow(frac):
    frac = min(1.0, max(0.0, frac))
    for (f0, c0), (f1, c1) in zip(PALETTE, PALETTE[1:]):
        if frac <= f1:
            w = (frac - f0) / (f1 - f0)
            return "#%02x%02x%02x" % tuple(int(round(c0[i] + w * (c1[i] - c0[i]))) for i in range(3))
    return "#ff0000"


def gp_palette():
    return "set palette defined (" + ", ".join("%g '#%02x%02x%02x'" % ((f,) + c) for f, c in PALETTE) + ")"


def gp_str(s):
    """A gnuplot single-quoted string."""
    return "'" + s.replace("'", "''") + "'"


def decimate(t, f, n):
    """At most about n points; the min and max of each bucket kept so that the peak survives."""
    if len(t) <= n:
        return list(zip(t, f))
    k = max(1, int(math.ceil(2.0 * len(t) / n)))
    out = []
    for s in range(0, len(t), k):
        seg = range(s, min(s + k, len(t)))
        fin = [i for i in seg if isfin(f[i])]
        if not fin:
            continue
        imax = max(fin, key=f.__getitem__)
        imin = min(fin, key=f.__getitem__)
        for i in sorted({imin, imax}):
            out.append((t[i], f[i]))
    return out


class Plotter:
    def __init__(self, gnuplot, outdir):
        self.gnuplot, self.outdir = gnuplot, outdir
        (outdir / "gnuplot").mkdir(exist_ok=True)
        (outdir / "data").mkdir(exist_ok=True)

    def data(self, name, rows, header=None):
        """Writes REPORT_DIR/data/name (blank lines where a row is None) and returns its path relative to REPORT_DIR."""
        with open(self.outdir / "data" / name, "w") as fh:
            if header:
                fh.write("# " + header + "\n")
            for r in rows:
                fh.write("\n" if r is None else " ".join("%.9g" % x if isinstance(x, float) else str(x) for x in r)
                         + "\n")
        return "data/" + name

    def render(self, png, script, width=900, height=620):
        """Runs one gnuplot script; returns (ok, message)."""
        head = ("set terminal pngcairo enhanced size %d,%d font 'DejaVu Sans,11' linewidth 1.3\n"
                "set encoding utf8\nset output %s\nset grid lc rgb '#dddddd'\nset key box opaque\n"
                % (width, height, gp_str(png)))
        gp = self.outdir / "gnuplot" / (Path(png).stem + ".gp")
        gp.write_text(head + script + "\nunset output\n")
        target = self.outdir / png
        if target.exists():
            target.unlink()
        try:
            p = subprocess.run([self.gnuplot, str(gp.relative_to(self.outdir))], capture_output=True, text=True,
                               timeout=180, cwd=str(self.outdir))
        except (OSError, subprocess.TimeoutExpired) as e:
            return False, "gnuplot could not run: %s" % e
        warn = "; ".join(ln.strip() for ln in p.stderr.splitlines() if ln.strip())[:400]
        if p.returncode != 0 or not target.exists() or target.stat().st_size == 0:
            return False, "gnuplot failed (status %d): %s" % (p.returncode, warn or "no output")
        return True, ""


class Figure:
    def __init__(self, key, title, png, sweeps):
        self.key, self.title, self.png, self.sweeps = key, title, png, sweeps
        self.ok, self.caption, self.note = False, "", ""

    def as_json(self):
        return {"title": self.title, "file": self.png if self.ok else None, "ok": self.ok, "sweeps": self.sweeps,
                "note": self.note}


class FigureList:
    """The report's figures in order (self.figures), each rendered with self.plot."""

    def figure(self, key, title, png, sweeps):
        fig = Figure(key, title, png, sweeps)
        self.figures.append(fig)
        return fig

    def render(self, fig, script, **kw):
        log("render %s" % fig.png)
        fig.ok, msg = self.plot.render(fig.png, script, **kw)
        if not fig.ok:
            fig.note = (fig.note + "; " if fig.note else "") + msg
            log("  FAILED: %s" % msg)

    def panels(self, n):
        cols = 1 if n == 1 else 2
        return int(math.ceil(n / cols)), cols
