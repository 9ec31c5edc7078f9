"""Line-level helpers shared by the readers: reading a file's lines, numbers with the line they came from, and the
one-line ValueError every reader raises for a file that is not the expected layout."""
import io
import math

import numpy as np
import pandas as pd


def fail(path, line, message):
    """Raise the readers' error: one line naming the file and (when known) the line."""
    where = "%s line %d" % (path, line) if line else str(path)
    raise ValueError("%s: %s" % (where, message))


def read_lines(path, what):
    """The file's lines (without line ends). A file that cannot be read or decoded raises ValueError naming it."""
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except OSError as e:
        fail(path, 0, "cannot read the %s file (%s)" % (what, e.strerror or e))
    try:
        text = raw.decode("ascii")
    except UnicodeDecodeError as e:
        # the line of the first byte that is not ASCII
        fail(path, raw.count(b"\n", 0, e.start) + 1, "not a %s file (a byte that is not ASCII text)" % what)
    return text.splitlines()


def number(token, path, line, name):
    """One finite number, or ValueError naming the file, the line and the field."""
    try:
        v = float(token)
    except ValueError:
        fail(path, line, "%s '%s' is not a number" % (name, token[:40]))
    if not math.isfinite(v):
        fail(path, line, "%s '%s' is not finite" % (name, token[:40]))
    return v


def integer(token, path, line, name, lo, hi):
    """One whole number in [lo, hi], or ValueError naming the file, the line and the field."""
    v = number(token, path, line, name)
    if v != math.floor(v) or not lo <= v <= hi:
        fail(path, line, "%s '%s' is not a whole number in [%d, %d]" % (name, token[:40], lo, hi))
    return int(v)


def _clean(a, nrow, ncol, nan_ok):
    """Whether a parsed array (or None) has the shape (nrow, ncol) and only finite values, NaN allowed in the columns
    nan_ok."""
    if a is None or a.shape != (nrow, ncol):
        return False
    bad = ~np.isfinite(a)
    for c in nan_ok:
        bad[:, c] &= ~np.isnan(a[:, c])
    return not bad.any()


def numbers(rows, linenos, names, path, nan_ok=()):
    """rows (lists of tokens, all of len(names)) as a 2-D float array; a token that is not a number, or a NaN or
    infinity outside the columns nan_ok (where NaN, not infinity, is a value), raises ValueError naming its line and
    column."""
    ncol = len(names)
    if not rows:
        return np.empty((0, ncol))
    try:
        a = np.array(rows, dtype=float)
    except ValueError:
        a = None  # find the first bad token below, in file order
    if _clean(a, len(rows), ncol, nan_ok):
        return a
    for k, row in enumerate(rows):
        for c, tok in enumerate(row):
            try:
                v = float(tok)
            except ValueError:
                fail(path, linenos[k], "%s '%s' is not a number" % (names[c], tok[:40]))
            if math.isnan(v) and c in nan_ok:
                continue
            if not math.isfinite(v):
                fail(path, linenos[k], "%s '%s' is not finite" % (names[c], tok[:40]))
    fail(path, 0, "unreadable numbers")  # not reached: the array failed only because of a token found above


def block(lines, linenos, names, path, nan_ok=()):
    """Lines of len(names) blank-separated numbers each -> 2-D float array, as numbers() checks them. Parsed by
    pandas' C reader; a block it does not read as exactly that (a line with another count of values, a token that is
    not a number, NaN or infinity where it is not a value) is read again line by line to name the line at fault."""
    ncol = len(names)
    if not lines:
        return np.empty((0, ncol))
    try:
        a = pd.read_csv(io.StringIO("\n".join(lines)), sep=r"\s+", header=None, names=list(range(ncol)),
                        dtype=float, skip_blank_lines=False, keep_default_na=False,
                        na_values=["nan", "NaN", "-nan"], engine="c").to_numpy()
    except (ValueError, pd.errors.ParserError):
        a = None
    if _clean(a, len(lines), ncol, nan_ok):
        return a
    rows = []
    for k, line in zip(linenos, lines):
        t = line.split()
        if len(t) != ncol:
            fail(path, k, "expected %d columns, found %d" % (ncol, len(t)))
        rows.append(t)
    return numbers(rows, linenos, names, path, nan_ok)
