"""What researchers compute from the files: the frames of a frame-oriented table, the force on a wall per .fstat
frame, and the peak of a log column."""
from collections import namedtuple

import numpy as np
import pandas as pd

Peak = namedtuple("Peak", "time value row")
Peak.__doc__ = "The largest value of a log column: its time [s, the log's clock], the value, and its row."


def frames(df):
    """(time, DataFrame) for each frame of a table from :func:`read_data` or :func:`read_fstat`, in file order.
    Frames without rows (a .fstat frame with no contact) are included, as empty DataFrames, when ``df.attrs``
    still holds the frame headers.

    >>> for t, contacts in frames(read_fstat("impact-out/impact.fstat")):
    ...     print(t, len(contacts))
    """
    groups = dict(iter(df.groupby("frame", sort=True)))
    heads = df.attrs.get("frames")
    if heads is None:
        for f, g in groups.items():
            yield float(g["time"].iloc[0]), g
        return
    for f, t in zip(heads["frame"], heads["time"]):
        yield float(t), groups.get(f, df.iloc[0:0])


def base_force(fstat_df, wall=-1, compressive_only=False):
    """The normal force on a wall per .fstat frame: the sum of ``fn`` over the contacts with ``j == wall`` -> Series
    indexed by the frame time [s, the simulation clock], 0 for a frame without such a contact.

    ``wall`` is the wall's ``j`` in the .fstat (``j = -1 - wallIndex``): -1 the base (the default; the sum is
    impact.log's ``F_base``), -5 the movable wall. ``fn`` is signed, > 0 pushing the grain off the wall (the normal
    is the wall's own, grain into wall), so the sum is the force the grains press on the wall with; an adhesive
    (negative) contact reduces it. ``compressive_only`` sums max(fn, 0) (impact.log's ``F_base_clipped``).
    Particle pairs (``j >= 0``) appear twice in the file and are not walls: ``wall`` must be negative.

    >>> F = base_force(read_fstat("impact-out/impact.fstat"))
    >>> F.idxmax(), F.max()                      # the largest base force among the saved frames
    """
    if wall >= 0:
        raise ValueError("wall %d is a particle index: walls are j = -1 - wallIndex (the base -1)" % wall)
    c = fstat_df[fstat_df["j"] == wall]
    fn = c["fn"].clip(lower=0) if compressive_only else c["fn"]
    per_frame = fn.groupby(c["frame"]).sum()
    heads = fstat_df.attrs.get("frames")
    if heads is None:  # only the frames with rows are known
        heads = fstat_df.groupby("frame", sort=True)["time"].first().reset_index()
    values = per_frame.reindex(heads["frame"].to_numpy(), fill_value=0.0).to_numpy(dtype=float)
    name = "F_base" if wall == -1 else "F_wall%d" % wall
    return pd.Series(values, index=pd.Index(heads["time"].to_numpy(dtype=float), name="time"), name=name)


def peak(log, column="F_base"):
    """The largest value of ``column`` (default F_base) of a log from :func:`read_log` (or any table with a ``time``
    column) -> Peak(time, value, row); the first row of the largest value if it occurs twice. summary.json's
    ``F_max_N`` is this value and its ``t_peak_s`` this time minus ``t_contact_s``.

    >>> p = peak(read_log("impact-out/impact.log"))
    >>> p.value, p.time
    """
    v = np.asarray(log[column], dtype=float)
    if v.size == 0 or np.isnan(v).all():
        raise ValueError("no value of %s to take the peak of" % column)
    k = int(np.nanargmax(v))
    return Peak(float(np.asarray(log["time"])[k]), float(v[k]), k)
