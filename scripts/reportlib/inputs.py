"""A sweep's results as the report uses them, read with the dpmimpact package (analysis/python/dpmimpact): results.csv
as one dict per row, Table I's masses, each run's summary.json and impact.log, and the frames of an impact.data
(Fig. 4). The files are parsed by dpmimpact's readers; a file they refuse becomes an InputError (results.csv: the
report stops with its one-line message) or a note (a run's own files: that run's curve or frame is left out)."""
import csv
import math
from pathlib import Path

try:
    import dpmimpact as dpm
    from dpmimpact.readers import RESULTS_NUMERIC
except ImportError as e:  # numpy or pandas missing, or the package not on the path
    dpm, RESULTS_NUMERIC, IMPORT_ERROR = None, [], e
else:
    IMPORT_ERROR = None

from .common import fnum, isfin


class InputError(Exception):
    pass


def require_dpmimpact():
    """InputError naming what is missing when the dpmimpact package (numpy, pandas) cannot be imported."""
    if dpm is None:
        raise InputError("the report reads its inputs with analysis/python/dpmimpact, which needs numpy and pandas "
                         "(%s); run it with the Python that has them, e.g. Debian's /usr/bin/python3 "
                         "(scripts/install-deps.sh installs python3-numpy python3-pandas python3-matplotlib)"
                         % IMPORT_ERROR)


def read_results(path):
    """results.csv -> [dict per row]: the text columns sweep, run, status, dir ('' when empty), every numeric column
    of the sweep runner (NaN when empty or absent), and dx_total_m, the wall's displacement from X0 at the impact's
    peak: the release's dx_release_m plus the impact's dx_max_m (the release's taken as 0 where it is missing)."""
    require_dpmimpact()
    try:
        df = dpm.read_results(str(path))
    except ValueError as e:
        raise InputError(str(e))
    runs = []
    for rec in df.to_dict("records"):
        r = {k: ("" if _missing(rec.get(k)) else str(rec.get(k)).strip()) for k in ("sweep", "run", "status", "dir")}
        for k in RESULTS_NUMERIC:
            r[k] = fnum(rec.get(k))
        r["dx_total_m"] = r["dx_max_m"] + (r["dx_release_m"] if isfin(r["dx_release_m"]) else 0.0)
        runs.append(r)
    return runs


def _missing(v):
    return v is None or (isinstance(v, float) and math.isnan(v))


def read_masses(path, runs):
    """Table I's masses (falling), from its CSV (data/table1-masses.csv: a wall_mass_kg column) or else from the
    table1 rows of results.csv."""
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
    """The run's summary.json as a dict; {} when it is missing or dpmimpact's reader refuses it."""
    p = Path(run_dir) / "summary.json"
    if not p.exists():
        return {}
    try:
        return dpm.read_summary(str(p))
    except ValueError:
        return {}


_LOG_CACHE = {}


def read_log(path):
    """impact.log -> dpmimpact's DataFrame (time, F_base, ..., z_p), read once per report. A file the reader refuses
    raises InputError with its message."""
    path = str(path)
    if path not in _LOG_CACHE:
        try:
            _LOG_CACHE[path] = dpm.read_log(path)
        except ValueError as e:
            raise InputError(str(e))
    return _LOG_CACHE[path]


def contact_time(summary, lg):
    """The time of first contact on the log's clock, with a note when it is not summary.json's t_contact_s: the
    projectile's placement (the first finite z_p of the log), else the log's start."""
    t = fnum(summary.get("t_contact_s"))
    if isfin(t):
        return t, ""
    if "z_p" in lg.columns:
        placed = lg["time"][lg["z_p"].notna()]
        if len(placed):
            return float(placed.iloc[0]), "t_contact_s missing: time of placement used"
    return float(lg["time"].iloc[0]) if len(lg) else 0.0, "t_contact_s missing: time from the start of the run"


def log_clock_offset(summary):
    """The simulation clock (impact.data's frames) minus the clock of summary.json's t_contact_s. Both are the
    simulation clock when t_contact_s >= t_start_s (offset 0); an impact.log counted from the run's start has
    t_contact_s (a few ms) below t_start_s (the restart's clock, 0.69 s for the shipped released bed): the offset is
    then t_start_s. A run from a bed file starts at 0, where the two agree."""
    t0, tc = fnum(summary.get("t_start_s")), fnum(summary.get("t_contact_s"))
    return t0 if isfin(t0) and isfin(tc) and tc < t0 else 0.0


def read_xballs(path):
    """A 3-D impact.data -> (the DataFrame of dpmimpact's read_data, [(time, bounds [xmin ymin zmin xmax ymax zmax])]
    per frame). InputError when the reader refuses the file or it is MercuryDPM's 2-D variant."""
    require_dpmimpact()
    try:
        d = dpm.read_data(str(path))
    except ValueError as e:
        raise InputError(str(e))
    if d.attrs.get("dimension") != 3:
        raise InputError("%s is a 2-D .data file (Fig. 4 needs x, y, z)" % path)
    heads = d.attrs["frames"][["time", "xmin", "ymin", "zmin", "xmax", "ymax", "zmax"]].to_numpy(dtype=float)
    return d, [(float(h[0]), [float(b) for b in h[1:]]) for h in heads]


def xballs_frame(d, i):
    """Frame i of read_xballs's table: (grains, projectile), lists of (x, y, z, r, |v|); the projectile is info 1."""
    f = d[d["frame"] == i]
    v = ((f["vx"] ** 2 + f["vy"] ** 2 + f["vz"] ** 2) ** 0.5).to_numpy(dtype=float)
    xyzr = f[["x", "y", "z", "r"]].to_numpy(dtype=float)
    proj = (f["info"] == 1).to_numpy()
    rows = [tuple(a) + (b,) for a, b in zip(xyzr.tolist(), v.tolist())]
    return [r for r, p in zip(rows, proj) if not p], [r for r, p in zip(rows, proj) if p]
