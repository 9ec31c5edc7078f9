"""summary.json: every fitted number, the checks, the figures and the notes of one report, for other programs."""
import datetime
import json
import math

from .constants import PAPER


class SummaryJson:
    """write_summary: summary.json from the state the other parts filled."""

    def write_summary(self):
        summary = {
            "generated": datetime.datetime.now().isoformat(timespec="seconds"),
            "sweep_out": str(self.sweep_out), "analyse": str(self.analyse.path),
            "counts": {s: {"done": len([r for r in self.runs if r["sweep"] == s]),
                           "not_done": len([r for r in self.failed if r["sweep"] == s])}
                       for s in self.sweeps_listed},
            "failed_runs": [{k: r[k] for k in ("sweep", "run", "status", "dir")} for r in self.failed],
            "paper": PAPER,
            "fits": {k: f.as_json() for k, f in self.fits.items()},
            "reference": self.reference,
            "checks": self.checks,
            "figures": {f.key: f.as_json() for f in self.figures},
            "notes": self.notes,
        }
        with open(self.out / "summary.json", "w") as fh:
            json.dump(_json_safe(summary), fh, indent=2)


def _json_safe(x):
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {str(k): _json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_json_safe(v) for v in x]
    return x
