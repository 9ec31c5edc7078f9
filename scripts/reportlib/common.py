"""Small helpers shared by every part of the report: the progress log, number parsing and formatting, and the nominal
v0 of Table I's speeds."""
import math

from .constants import NOMINAL_V0


def log(msg):
    print("report: " + msg, flush=True)


def isfin(x):
    return isinstance(x, (int, float)) and math.isfinite(x)


def fnum(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return float("nan")


def fmt(x, sig=4):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    if x == 0:
        return "0"
    if abs(x) >= 1e5 or abs(x) < 1e-3:
        return "%.*e" % (sig - 1, x)
    return "%.*g" % (sig, x)


def fm(m):
    """A wall mass as Table I prints it (up to 5 significant digits)."""
    return "%.5g" % m if isfin(m) else "n/a"


def pm(value, sigma, sig=4):
    return fmt(value, sig) + ("" if not isfin(sigma) else " ± " + fmt(sigma, 2))


def rel(ours, paper):
    if not isfin(ours) or not isfin(paper) or paper == 0:
        return "n/a"
    return "%+.1f %%" % (100 * (ours - paper) / paper)


def v0_key(v0):
    for nominal, _ in NOMINAL_V0:
        if isfin(v0) and abs(v0 - nominal) <= 1e-3 * nominal:
            return nominal
    return round(v0, 6) if isfin(v0) else v0


def v0_label(v0):
    for nominal, label in NOMINAL_V0:
        if isfin(v0) and abs(v0 - nominal) <= 1e-3 * nominal:
            return label
    return fmt(v0, 4)


def same_mass(a, b):
    return isfin(a) and isfin(b) and abs(a - b) <= 1e-4 * max(abs(a), abs(b))


def logspace(lo, hi, n=200):
    return [lo * (hi / lo) ** (i / (n - 1)) for i in range(n)]
