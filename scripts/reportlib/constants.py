"""Constants of the report: the paper's fitted values, the geometry of Eqs. 8-13, the sweeps and results.csv's columns,
the checks' thresholds and the figures' colours (results.csv's columns are dpmimpact's, analysis/python)."""
import math
from pathlib import Path

# the repository's root (this file is scripts/reportlib/constants.py)
REPO = Path(__file__).resolve().parent.parent.parent

# The paper's numbers (Secs. III-IV).
PAPER = {
    "a": 2.49, "alpha": 1.36, "W*": 5.19,
    "a_stiff": 10.11, "alpha_stiff": 1.25, "W*_stiff": 4.97,
    "muK": 1.59, "zeta": 102.3, "dx0": 29.8, "mu_eff": 1.29,
    "peak": 60.0, "rest": 5.0, "weight": 9.87,
}
PAPER["beta"] = PAPER["alpha"] / (2 - PAPER["alpha"])                    # Eq. 16: 2.125 (text: "about 2.1")
PAPER["beta_stiff"] = PAPER["alpha_stiff"] / (2 - PAPER["alpha_stiff"])  # 1.667 (text: "about 1.6")

# Geometry of Eqs. 8-13 (the same defaults as analyse: A = X0 Z0, M_ref = 3.49 kg).
X0, Y0, AREA, ETA, MREF = 0.1, 0.16, 0.01, 0.21, 3.49
STATIC_MASS = 3.4914
ALPHA_P_MIN = 0.05  # the alpha(r_p) check: alphas consistent at the 95 % level
NOMINAL_V0 = [(10.0, "10"), (10 / math.sqrt(2), "10/√2"), (10 / math.sqrt(4), "10/√4"), (10 / math.sqrt(8), "10/√8")]
SWEEPS = ["table1", "fig9", "fig11", "fig12"]  # the paper's: a note when one is absent
OPTIONAL_SWEEPS = ["ensemble"]  # drawn when present (F_max(M_w) over fills and impact points)
SLID_M = 1e-3  # a wall whose release moved it more than this [m] "slid" (the trend check's split)
# rainbow from blue (largest mass) to red (lightest), as in the paper's Figs. 7, 8 and 13
PALETTE = [(0.0, (0, 0, 255)), (0.33, (0, 200, 255)), (0.5, (0, 190, 0)), (0.67, (240, 200, 0)), (1.0, (255, 0, 0))]
SERIES = ["#1f4fd8", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"]
