"""A sweep's releases (drivers/sweep.py's layout: SWEEP/releases/<bed>-<M_w>/release.json and release-wall.log)
against the paper's Eq. 9: each wall's slide, the grains' push at rest before the release, the wall's friction
thresholds and the critical mass below which a wall can start sliding. Used by scripts/release-vs-eq9.py and
scripts/friction-readings.py; standard library only."""
import csv
import json
import math
import os
import statistics

from . import laws
from .constants import ETA, PAPER

G = 9.8  # m/s^2
FLOOR = 1e-5  # [m] slides below it agree with Eq. 9's below it (1/200 of the smallest grain radius, 2 mm)


def eq9(mass):
    """The paper's Eq. 9 with its fit (Delta x_0 = 29.8 m, zeta = 102.3, eta = 0.21 1/kg) [m]."""
    return laws.eq9(mass, PAPER["dx0"], PAPER["zeta"])


def agrees(dx, mass, floor=FLOOR):
    """Eq. 9's test: the mean slide within a factor of 2 of Eq. 9's, or both below the floor [m]."""
    e = eq9(mass)
    return (dx < floor and e < floor) or (dx > 0 and 0.5 <= dx / e <= 2)


def first_push(log):
    """F_push [N] of the first data row of a release-wall.log (time dx_wall v_wall F_push sliding)."""
    with open(log) as f:
        for line in f:
            parts = line.split()
            if not parts or line.startswith("#") or parts[0] == "time":
                continue
            return float(parts[3])
    raise ValueError(f"{log}: no data row")


def slide_at(log, at):
    """The wall's displacement [m] `at` seconds after the first row of a release-wall.log (linear between rows; the
    last row's once the log ends, the wall then at rest). The first row comes --log-every steps after the release
    (0.11 ms at the default 100 x t_c/50)."""
    t0 = prev = None
    with open(log) as f:
        for line in f:
            parts = line.split()
            if not parts or line.startswith("#") or parts[0] == "time":
                continue
            t, x = float(parts[0]), float(parts[1])
            t0 = t if t0 is None else t0
            if t - t0 >= at:
                if prev is None or t == prev[0]:
                    return x
                return prev[1] + (x - prev[1]) * (t0 + at - prev[0]) / (t - prev[0])
            prev = (t, x)
    if prev is None:
        raise ValueError(f"{log}: no data row")
    return prev[1]


def releases(sweep, at=None):
    """One dict per finished release of SWEEP: its bed, mass, eta, static ratio, slide, thresholds, the pushes, and
    Eq. 9's slide. The slide is the release's final one, or with `at` [s] the wall's displacement that long after the
    release (the reading where the impact starts before the wall rests). F_rest (the bed's push at rest) is the mean
    first F_push of the bed's releases whose wall did not move; M_c = sqrt(F_rest / (s eta g)). SystemExit with one
    line when there is none."""
    root = os.path.join(sweep, "releases")
    if not os.path.isdir(root):
        raise SystemExit(f"error: '{sweep}' has no releases folder (drivers/sweep.py --out DIR)")
    rows = []
    for name in sorted(os.listdir(root)):
        d = os.path.join(root, name)
        rec = os.path.join(d, "release.json")
        if not os.path.isfile(rec):
            continue  # not finished
        j = json.load(open(rec))
        m = float(j["input_wall-mass"])
        log = os.path.join(d, "release-wall.log")
        push = first_push(log)
        ratio = float(j.get("wall_static_ratio", 1.0))  # absent: the scene's 1
        eta = float(j.get("input_eta", ETA))  # release --eta, if given
        rows.append(dict(sweep=sweep, bed=name.rsplit("-", 1)[0], wall_mass_kg=m, eta=eta, static_ratio=ratio,
                         F_push_first_row_N=push, threshold_N=eta * m * m * G,
                         static_threshold_N=ratio * eta * m * m * G,
                         dx_release_m=j["dx_final_m"] if at is None else slide_at(log, at),
                         dx_final_m=j["dx_final_m"], F_wall_rest_N=j["F_wall_N"], F_base_rest_N=j["F_base_N"], dx_eq9_m=eq9(m),
                         time_step_factor=j.get("input_time-step-factor", "")))
    if not rows:
        raise SystemExit(f"error: '{root}' holds no finished release (release.json)")
    for bed in {r["bed"] for r in rows}:
        still = [r["F_push_first_row_N"] for r in rows if r["bed"] == bed and r["dx_final_m"] == 0]
        rest = statistics.fmean(still) if still else float("nan")
        for r in rows:
            if r["bed"] == bed:
                r["F_rest_N"], r["M_c_kg"] = rest, math.sqrt(rest / (r["static_ratio"] * r["eta"] * G))
    return rows


def mean_sd(values):
    """(mean, sd) of the finite values; NaN where there are none (sd: fewer than two)."""
    v = [x for x in values if math.isfinite(x)]
    return (statistics.fmean(v) if v else float("nan")), (statistics.stdev(v) if len(v) > 1 else float("nan"))


def per_mass(rows):
    """{M_w: (mean, sd) of the slide over the beds}, heaviest first."""
    out = {}
    for m in sorted({r["wall_mass_kg"] for r in rows}, reverse=True):
        out[m] = mean_sd([r["dx_release_m"] for r in rows if r["wall_mass_kg"] == m])
    return out


def write_table(out, stem, rows, text):
    """OUT/STEM.csv (one row per dict, the first one's keys as the header) and OUT/STEM.md (the text)."""
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, stem + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out, stem + ".md"), "w") as f:
        f.write(text)
