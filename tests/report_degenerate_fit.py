#!/usr/bin/env python3
"""The report's comparison table sets no fitted value beside the paper's as agreement when the fit is degenerate:
Eq. 17 with muK = 80 +- 2.3e5 (a standard error beyond the value) reads "undetermined", with no difference to the
paper's; a determined fit (alpha = 1.30 +- 0.05) keeps its value and difference.
Usage: report_degenerate_fit.py REPO
"""
import os
import sys

sys.path.insert(0, os.path.join(sys.argv[1], "scripts"))
from reportlib.analyse import Fit  # noqa: E402
from reportlib.markdown import MarkdownReport  # noqa: E402

master = Fit("master_constant", "Eq. 17 with constant muK (Fig. 13)")
master.ok = True
master.params = {"a": 7.5, "a_sigma": 0.4, "alpha": 1.30, "alpha_sigma": 0.05, "W_star_N": 9.4, "W_star_N_sigma": 0.3,
                 "muK": 80.0, "muK_sigma": 2.3e5}
report = MarkdownReport()
report.fits = {"master_constant": master}
report.reference = None
rows = {q: (ours, diff) for q, ours, paper, diff, _ in report.comparison_rows()}
ours, diff = rows["Eq. 17 (constant K): μK"]
assert ours.startswith("undetermined") and diff == "n/a", (ours, diff)
ours, diff = rows["Eq. 17 (constant K): α"]
assert not ours.startswith("undetermined") and diff != "n/a", (ours, diff)
print("ok: muK = 80 +- 2.3e5 reads %r; alpha keeps %r, %s from the paper's" % (rows["Eq. 17 (constant K): μK"][0], ours, diff))
