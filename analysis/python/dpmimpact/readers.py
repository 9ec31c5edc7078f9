"""Readers of the files the project's programs write (docs/file-formats.md), and of MercuryDPM's versions of them.

Every reader returns numpy arrays or pandas DataFrames in SI units and raises ValueError with one line naming the
file and the line when the file is not the expected layout (as analysis/Readers.cc refuses it).
"""
import csv
import io
import json
import math
import os

import numpy as np
import pandas as pd

from ._text import block, fail, integer, number, read_lines

# .data: a frame header, then one line per particle in id order
DATA_HEADER_3D = ["N", "time", "xmin", "ymin", "zmin", "xmax", "ymax", "zmax"]
DATA_COLUMNS_3D = ["x", "y", "z", "vx", "vy", "vz", "r", "ox", "oy", "oz", "wx", "wy", "wz", "info"]
# MercuryDPM's 2-D variant: `N time xmin ymin xmax ymax`, then `x y vx vy r theta wz info`
DATA_HEADER_2D = ["N", "time", "xmin", "ymin", "xmax", "ymax"]
DATA_COLUMNS_2D = ["x", "y", "vx", "vy", "r", "theta", "wz", "info"]
# .fstat: three '#' lines per frame, then one line per contact
FSTAT_COLUMNS = ["time", "i", "j", "cx", "cy", "cz", "delta", "deltat", "fn", "ft", "nx", "ny", "nz", "tx", "ty", "tz"]
FSTAT_FRAME_COLUMNS = ["frame", "time", "xmin", "ymin", "zmin", "xmax", "ymax", "zmax", "rmin", "rmax"]
# .ene: MercuryDPM's older header names and the names this code writes
ENE_OLD_NAMES = {"t": "time", "ene_gra": "gravitEnergy", "ene_kin": "traKineticEnergy", "ene_rot": "rotKineticEnergy",
                 "ene_ela": "elasticEnergy", "X_COM": "centerOfMassX", "Y_COM": "centerOfMassY",
                 "Z_COM": "centerOfMassZ"}
# impact.log: the columns it must have; NaN is a value only in the projectile's columns before it is placed
LOG_REQUIRED = ["time", "F_base"]
NAN_COLUMNS = ("z_p", "vz_p")
# results.csv (drivers/sweep.py): the text columns; every other column is a number (empty: NaN)
RESULTS_TEXT = ["sweep", "run", "status", "dir"]
RESULTS_NUMERIC = ["fill_seed", "offset_y_m", "wall_mass_kg", "v0_mps", "h0_m", "projectile_radius_m",
                   "stiffness_Npm", "v_impact_mps", "W_star_N", "F_max_N", "t_peak_s", "t_contact_s", "dx_max_m",
                   "dx_release_m", "max_overlap_ratio", "energy_error", "time_step_s", "wall_s", "threads"]
RESULTS_REQUIRED = ["sweep", "status", "wall_mass_kg", "v0_mps", "F_max_N", "dir"]
MAX_JSON_BYTES = 1 << 24


def _frame_table(rows, columns):
    t = pd.DataFrame(rows, columns=columns)
    return t.astype({"frame": int})


def read_data(path):
    """A .data file (MercuryDPM's xballs layout) -> one DataFrame, a row per particle per frame.

    Columns: ``frame`` (0, 1, ...), ``time`` [s, the simulation clock], ``id`` (the particle's place in its frame),
    then for a 3-D file ``x y z vx vy vz r ox oy oz wx wy wz info`` (``ox oy oz``: MercuryDPM's orientation, 0 in this
    code's files; ``info``: the species, 1 for the projectile) and for MercuryDPM's 2-D variant (6-value header)
    ``x y vx vy r theta wz info``. ``df.attrs["frames"]`` is a DataFrame of the frame headers (``frame time N`` and
    the box ``xmin ... zmax``); ``df.attrs["dimension"]`` is 3 or 2. Iterate the frames with :func:`frames`.

    >>> d = read_data("impact-out/impact.data")
    >>> d[d.frame == d.frame.max()].z.max()      # the highest particle centre in the last frame [m]
    """
    lines = read_lines(path, ".data")
    heads, rows, linenos = [], [], []
    dim = None
    k = 0
    while k < len(lines):
        t = lines[k].split()
        k += 1
        if not t:
            continue
        if len(t) not in (6, 8) or (dim is not None and len(t) != (8 if dim == 3 else 6)):
            fail(path, k, "expected a frame header 'N time xmin ymin zmin xmax ymax zmax' (3-D) or 'N time xmin ymin "
                          "xmax ymax' (2-D), found %d values" % len(t))
        dim = 3 if len(t) == 8 else 2
        names = DATA_HEADER_3D if dim == 3 else DATA_HEADER_2D
        cols = DATA_COLUMNS_3D if dim == 3 else DATA_COLUMNS_2D
        n = integer(t[0], path, k, "N", 0, 2 ** 31 - 1)
        h = [number(v, path, k, names[c + 1]) for c, v in enumerate(t[1:])]
        heads.append([len(heads), h[0], n] + (h[1:] if dim == 3 else [h[1], h[2], math.nan, h[3], h[4], math.nan]))
        if k + n > len(lines):
            fail(path, len(lines), "truncated frame at time %s (%d of %d particles)" % (t[1], len(lines) - k, n))
        rows.extend(lines[k:k + n])  # a blank line among them is refused, as by the C++ reader
        linenos.extend(range(k + 1, k + n + 1))
        k += n
    cols = DATA_COLUMNS_3D if dim != 2 else DATA_COLUMNS_2D
    a = block(rows, linenos, cols, path)
    r = a[:, cols.index("r")]
    if (r <= 0).any():
        b = int(np.argmax(r <= 0))
        fail(path, linenos[b], "r %s m must be > 0" % rows[b].split()[cols.index("r")])
    counts = [h[2] for h in heads]
    df = pd.DataFrame(a, columns=cols)
    df.insert(0, "frame", np.repeat(np.arange(len(heads)), counts))
    df.insert(1, "time", np.repeat([h[1] for h in heads], counts))
    df.insert(2, "id", np.concatenate([np.arange(n) for n in counts]) if counts else np.empty(0, dtype=int))
    df["info"] = df["info"].astype(int) if (df["info"] == df["info"].round()).all() else df["info"]
    df.attrs["frames"] = _frame_table(heads, ["frame", "time", "N", "xmin", "ymin", "zmin", "xmax", "ymax", "zmax"])
    df.attrs["dimension"] = dim or 3
    return df


def read_fstat(path):
    """A .fstat file (contacts per frame) -> one DataFrame, a row per contact.

    Columns: ``frame`` (0, 1, ...), then the contact line's ``time i j cx cy cz delta deltat fn ft nx ny nz tx ty tz``
    (time on the simulation clock; ``i`` a particle, ``j`` a particle or a wall ``j = -1 - wallIndex``: the base is
    -1, the movable wall -5; ``fn`` the signed normal force [N], > 0 pushing the grain off; ``deltat`` the spring
    length, taken as its magnitude since MercuryDPM writes either sign). ``i`` and ``j`` are integers.
    ``df.attrs["frames"]`` holds every frame header, frames without contacts included: ``frame time xmin ymin zmin
    xmax ymax zmax rmin rmax`` (NaN where a header line lacks them).

    >>> c = read_fstat("impact-out/impact.fstat")
    >>> c[c.j == -1].groupby("time").fn.sum()    # the base force per frame (see base_force)
    """
    lines = read_lines(path, ".fstat")
    heads, rows, linenos, frame_of_row = [], [], [], []
    header_line = 0  # the '#' line of the frame header just read (1-3), 0 before the first
    for k, line in enumerate(lines, 1):
        s = line.lstrip()
        if not s:
            continue
        if s[0] != "#":  # a contact line: checked below, all at once
            if not heads:
                fail(path, k, "contact line before the first frame header")
            header_line = 3
            rows.append(line)
            linenos.append(k)
            frame_of_row.append(len(heads) - 1)
            continue
        t = line.split()
        if t[0] != "#":
            fail(path, k, "expected '#' and the frame header's values, found '%s'" % t[0][:40])
        if header_line in (0, 3):
            if len(t) < 2:
                fail(path, k, "frame header without time")
            v = [number(x, path, k, "time" if c == 0 else "value %d" % (c + 2)) for c, x in enumerate(t[1:])]
            heads.append([len(heads), v[0]] + [math.nan] * 8)
            header_line = 1
        elif header_line == 1:
            names = FSTAT_FRAME_COLUMNS[2:8]
            v = [number(x, path, k, names[c] if c < 6 else "value %d" % (c + 2)) for c, x in enumerate(t[1:])]
            if len(v) >= 6:
                heads[-1][2:8] = v[:6]
            header_line = 2
        else:
            v = [number(x, path, k, ("rmin", "rmax")[c] if c < 2 else "value %d" % (c + 2))
                 for c, x in enumerate(t[1:])]
            if len(v) >= 2:
                if not 0 <= v[0] <= v[1]:
                    fail(path, k, "rmin %s m and rmax %s m must satisfy 0 <= rmin <= rmax" % (t[1], t[2]))
                heads[-1][8:10] = v[:2]
            header_line = 3
    a = block(rows, linenos, FSTAT_COLUMNS, path)
    i, j = a[:, 1], a[:, 2]
    bad = (i != np.floor(i)) | (j != np.floor(j)) | (i < 0) | (np.abs(a[:, 1:3]) > 2 ** 31 - 1).any(axis=1) | (i == j)
    if bad.any():
        b = int(np.argmax(bad))
        ti, tj = rows[b].split()[1:3]
        msg = ("i %s and j %s: a particle in contact with itself" % (ti, tj) if i[b] == j[b] else
               "i %s and j %s must be whole numbers, i >= 0" % (ti, tj))
        fail(path, linenos[b], msg)
    df = pd.DataFrame(a, columns=FSTAT_COLUMNS)
    df["i"] = df["i"].astype(np.int64)
    df["j"] = df["j"].astype(np.int64)
    df["deltat"] = df["deltat"].abs()
    df.insert(0, "frame", np.asarray(frame_of_row, dtype=int))
    df.attrs["frames"] = _frame_table(heads, FSTAT_FRAME_COLUMNS)
    return df


def read_table(path, nan_columns=NAN_COLUMNS, what="table"):
    """A blank-separated table -> DataFrame: lines starting with '#' and blank lines skipped, the first other line
    names the columns (each once), every further line holds one finite number per column (NaN is also a value in
    the columns ``nan_columns``). The '#' lines before the header are kept in ``df.attrs["comments"]``.

    >>> t = read_table("impact-out/impact.ene")
    """
    lines = read_lines(path, what)
    columns, rows, linenos, comments = None, [], [], []
    for k, line in enumerate(lines, 1):
        s = line.lstrip()
        if not s or s[0] == "#":
            if s and columns is None:
                comments.append(line.strip())
            continue
        if columns is not None:
            rows.append(line)
            linenos.append(k)
            continue
        t = line.split()
        for c, name in enumerate(t):
            if name in t[:c]:
                fail(path, k, "column '%s' is named twice" % name[:40])
        columns = t
    if columns is None:
        fail(path, 0, "no header line")
    nan_ok = [c for c, name in enumerate(columns) if name in nan_columns]
    a = block(rows, linenos, ["column '%s'" % c for c in columns], path, nan_ok)
    df = pd.DataFrame(a, columns=columns)
    df.attrs["comments"] = comments
    return df


def read_ene(path):
    """A .ene file -> DataFrame, one row per saved step: ``time gravitEnergy traKineticEnergy rotKineticEnergy
    elasticEnergy centerOfMassX centerOfMassY centerOfMassZ`` [s, J, m] and, in this code's files, the energy
    dissipated so far ``dissipatedNormal dissipatedTangential dissipatedSliding`` [J]. MercuryDPM's older header
    ``t ene_gra ene_kin ene_rot ene_ela X_COM Y_COM Z_COM`` is read under the same names.

    >>> e = read_ene("impact-out/impact.ene")
    >>> e.traKineticEnergy.max()                 # the largest translational kinetic energy [J]
    """
    df = read_table(path, nan_columns=(), what=".ene")
    names = [ENE_OLD_NAMES.get(c, c) for c in df.columns]
    if len(set(names)) != len(names):
        fail(path, 0, "the columns %s name a quantity twice" % " ".join(df.columns))
    df.columns = names
    if "time" not in df.columns:
        fail(path, 0, "no column 'time' (or 't')")
    return df


def read_log(path):
    """impact.log -> DataFrame, one row per step: ``time F_base F_base_clipped x_wall v_wall z_p vz_p`` (time [s]
    on the simulation clock, as the .fstat and .data; F_base the base's signed
    normal force [N], F_base_clipped its compressive part; x_wall, v_wall the movable wall; z_p, vz_p the
    projectile, NaN before it is placed). The '#' line above the header is ``df.attrs["comments"]``.

    >>> log = read_log("impact-out/impact.log")
    >>> peak(log)                                # time and value of the largest F_base
    """
    df = read_table(path, what="impact log")
    for c in LOG_REQUIRED:
        if c not in df.columns:
            fail(path, 0, "no column '%s' (header: %s)" % (c, " ".join(df.columns)))
    return df


def read_json(path):
    """summary.json, fill.json, release.json (or any JSON object) -> dict. Not an object, or not JSON, raises
    ValueError naming the file and the line.

    >>> s = read_json("impact-out/summary.json")
    >>> s["F_max_N"], s["input_wall-mass"]
    """
    try:
        size = os.path.getsize(path)
        if size > MAX_JSON_BYTES:
            fail(path, 0, "%d bytes: more than the limit of %d for a JSON file" % (size, MAX_JSON_BYTES))
        with open(path, "rb") as fh:
            text = fh.read().decode("utf-8")
    except OSError as e:
        fail(path, 0, "cannot read the JSON file (%s)" % (e.strerror or e))
    except UnicodeDecodeError:
        fail(path, 0, "not a JSON file (not UTF-8 text)")
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as e:
        fail(path, e.lineno, "not JSON: %s (column %d)" % (e.msg, e.colno))
    if not isinstance(obj, dict):
        fail(path, 1, "not a JSON object")
    return obj


def read_summary(run):
    """A run's summary.json -> dict; ``run`` is the file or the run's folder."""
    p = os.path.join(run, "summary.json") if os.path.isdir(run) else run
    return read_json(p)


def read_results(path):
    """A sweep's results.csv (drivers/sweep.py) -> DataFrame, one row per impact: text columns ``sweep run status
    dir`` and numbers (``wall_mass_kg v0_mps ... F_max_N t_peak_s ... threads``; NaN where empty, as for a failed
    run). ``path`` may also be the sweep's folder. Lines starting with '#' are skipped.

    >>> r = read_results("sweep/results.csv")
    >>> r[(r.sweep == "table1") & (r.status == "done")].plot.scatter("wall_mass_kg", "F_max_N")
    """
    if os.path.isdir(path):
        path = os.path.join(path, "results.csv")
    lines = read_lines(path, "results")
    numbered = [(k, line) for k, line in enumerate(lines, 1) if line.strip() and not line.lstrip().startswith("#")]
    if not numbered:
        fail(path, 0, "no header line")
    reader = csv.reader(io.StringIO("\n".join(line for _, line in numbered)))
    try:
        records = list(reader)
    except csv.Error as e:
        fail(path, numbered[min(reader.line_num, len(numbered)) - 1][0], "not CSV: %s" % e)
    if len(records) != len(numbered):  # a quoted field over several lines: not what the sweep writes
        fail(path, 0, "a quoted field spans lines")
    header = [h.strip() for h in records[0]]
    for c, name in enumerate(header):
        if name in header[:c]:
            fail(path, numbered[0][0], "column '%s' is named twice" % name[:40])
    missing = [c for c in RESULTS_REQUIRED if c not in header]
    if missing:
        fail(path, numbered[0][0], "no column %s (header: %s)" % (", ".join(missing), ",".join(header)))
    data = {h: [] for h in header}
    for (k, _), rec in zip(numbered[1:], records[1:]):
        if len(rec) != len(header):
            fail(path, k, "%d values for %d columns" % (len(rec), len(header)))
        for h, v in zip(header, rec):
            data[h].append(v.strip())
    for c, h in enumerate(header):
        if h in RESULTS_TEXT:
            continue
        values = []
        for (k, _), v in zip(numbered[1:], data[h]):
            try:
                values.append(float(v) if v else math.nan)
            except ValueError:
                if h in RESULTS_NUMERIC:
                    fail(path, k, "column '%s': '%s' is not a number" % (h, v[:40]))
                values = None  # a column of someone else's: text
                break
        if values is not None:
            data[h] = values
    return pd.DataFrame(data, columns=header)


def read(path):
    """Any of the files above, by its name: ``.data``, ``.fstat``, ``.ene``, ``.log``, ``.json``, ``.csv``."""
    readers = {".data": read_data, ".fstat": read_fstat, ".ene": read_ene, ".log": read_log, ".json": read_json,
               ".csv": read_results}
    ext = os.path.splitext(str(path))[1]
    if ext not in readers:
        fail(path, 0, "no reader for '%s' files (%s)" % (ext, ", ".join(readers)))
    return readers[ext](path)
