"""Reading a sweep's results: results.csv, Table I's masses, each run's summary.json and impact.log, and the frames of
a MercuryDPM .data file (Fig. 4)."""
import csv
import json
import math
from pathlib import Path

from .common import fnum, isfin
from .constants import NUMERIC, REQUIRED


class InputError(Exception):
    pass


def read_results(path):
    with open(path, newline="") as fh:
        lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    reader = csv.DictReader(lines)
    if reader.fieldnames is None:
        raise InputError("%s is empty" % path)
    missing = [c for c in REQUIRED if c not in reader.fieldnames]
    if missing:
        raise InputError("%s lacks the column(s) %s (header: %s)" % (path, ", ".join(missing),
                                                                     ",".join(reader.fieldnames)))
    runs = []
    for i, row in enumerate(reader):
        r = {k: (row.get(k) or "").strip() for k in ("sweep", "run", "status", "dir")}
        r["line"] = i + 2
        for k in NUMERIC:
            r[k] = fnum(row.get(k))
        # the wall's displacement from X0 at the peak of the impact: the release's plus the impact's own
        r["dx_total_m"] = r["dx_max_m"] + (r["dx_release_m"] if isfin(r["dx_release_m"]) else 0.0)
        runs.append(r)
    return runs


def read_masses(path, runs):
    """Table I's masses (falling), from the CSV or else from the table1 rows."""
    if path and Path(path).exists():
        with open(path, newline="") as fh:
            lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
        masses = []
        for row in csv.DictReader(lines):
            m = fnum(row.get("wall_mass_kg", row.get("M_w", "")))
            if isfin(m):
                masses.append(m)
        if masses:
            return sorted(masses, reverse=True), "%s (%d masses)" % (path, len(masses))
    masses = sorted({r["wall_mass_kg"] for r in runs if r["sweep"] == "table1" and isfin(r["wall_mass_kg"])},
                    reverse=True)
    return masses, "the masses present in results.csv (%d; no Table I CSV at %s)" % (len(masses), path)


def read_summary(run_dir):
    p = run_dir / "summary.json"
    if not p.exists():
        return {}
    try:
        with open(p) as fh:
            return json.load(fh)
    except (OSError, ValueError):
        return {}


_LOG_CACHE = {}


def read_log(path):
    """impact.log -> dict of columns (time, F_base, x_wall, ...) as lists of floats."""
    path = str(path)
    if path in _LOG_CACHE:
        return _LOG_CACHE[path]
    cols, data = None, None
    with open(path) as fh:
        for line in fh:
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            parts = s.split()
            if cols is None:
                if parts[0] == "time":
                    cols = parts
                    data = [[] for _ in cols]
                    continue
                raise InputError("%s: expected the header line 'time F_base ...', got '%s'" % (path, s[:60]))
            if len(parts) < len(cols):
                continue  # a partial last line of a run still being written
            for j in range(len(cols)):
                data[j].append(fnum(parts[j]))
    if cols is None:
        raise InputError("%s has no header line" % path)
    out = dict(zip(cols, data))
    for need in ("time", "F_base"):
        if need not in out:
            raise InputError("%s lacks the column %s" % (path, need))
    _LOG_CACHE[path] = out
    return out


def contact_time(summary, lg):
    """Time of first contact from the run's start: summary.json's t_contact_s, else the projectile's placement."""
    t = fnum(summary.get("t_contact_s"))
    if isfin(t):
        return t, ""
    zp = lg.get("z_p")
    if zp:
        for t, z in zip(lg["time"], zp):
            if isfin(z):
                return t, "t_contact_s missing: time of placement used"
    return 0.0, "t_contact_s missing: time from the start of the run"


def index_xballs(path):
    """Frames of a MercuryDPM .data file: [(time, byte offset of its first particle line, N, bounds)]."""
    frames = []
    with open(path, "rb") as fh:
        while True:
            line = fh.readline()
            if not line:
                break
            parts = line.split()
            if not parts:
                continue
            if len(parts) != 8:
                raise InputError("%s: expected a frame header 'N time xmin ymin zmin xmax ymax zmax' at byte %d"
                                 % (path, fh.tell() - len(line)))
            n = int(float(parts[0]))
            frames.append((float(parts[1]), fh.tell(), n, [float(x) for x in parts[2:]]))
            for _ in range(n):
                if not fh.readline():
                    raise InputError("%s: the frame at t = %s is truncated" % (path, parts[1].decode()))
    return frames


def read_xballs_frame(path, offset, n):
    grains, projectile = [], []
    with open(path, "rb") as fh:
        fh.seek(offset)
        for _ in range(n):
            p = fh.readline().split()
            x, y, z, vx, vy, vz, r = (float(v) for v in p[:7])
            info = int(float(p[13])) if len(p) > 13 else 0
            (projectile if info == 1 else grains).append((x, y, z, r, math.sqrt(vx * vx + vy * vy + vz * vz)))
    return grains, projectile
