"""The report: the sweep loaded, the fits, the trend checks, every figure, then report.md and summary.json."""
from pathlib import Path

from .checks import TrendChecks
from .common import log
from .ensemble import EnsembleAnalysis
from .fig_ensemble import EnsembleFigure
from .fig_force import ForceFigures
from .fig_mass import MassFigures
from .fig_snapshots import SnapshotFigure
from .fig_speed import SpeedFigures
from .fits import Fits
from .markdown import MarkdownReport
from .plotting import FigureList, Plotter
from .summary import SummaryJson
from .sweep import SweepData


class Report(SweepData, Fits, TrendChecks, EnsembleAnalysis, FigureList, SnapshotFigure, ForceFigures, MassFigures,
             SpeedFigures, EnsembleFigure, MarkdownReport, SummaryJson):
    """One report of one sweep directory; each part is a mixin of its own module, sharing the state set here and in
    SweepData.load."""

    def __init__(self, args):
        self.args = args
        self.sweep_out = Path(args.sweep_out).resolve()
        self.out = Path(args.out).resolve()
        self.notes, self.figures, self.fits = [], [], {}
        self.checks = {}
        self.reference = {}

    def generate(self):
        self.out.mkdir(parents=True, exist_ok=True)
        self.load()
        self.plot = Plotter(self.args.gnuplot, self.out)
        self.fit_all()
        self.check_monotonic()
        self.check_alpha_rp()
        self.check_ensemble()
        for f in (self.fig04, self.fig06, self.fig07, self.fig08, self.fig09, self.fig10, self.fig11, self.fig12,
                  self.fig13, self.fig_dx, self.fig_ensemble):
            f()
        self.write()
        made = [f.png for f in self.figures if f.ok]
        log("%d figures: %s" % (len(made), ", ".join(made)))

    def write(self):
        self.write_markdown()
        self.write_summary()
        log("wrote %s and %s" % (self.out / "report.md", self.out / "summary.json"))
