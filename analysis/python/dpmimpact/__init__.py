"""dpmimpact: readers of the files the impact programs write (docs/file-formats.md, docs/python.md), as numpy arrays
and pandas DataFrames, and the helpers researchers compute from them.

Readers (each raises ValueError, one line naming the file and the line, on a file that is not its layout):
    read_data(path)      .data (xballs; 3-D, or MercuryDPM's 2-D variant) -> DataFrame, a row per particle per frame
    read_fstat(path)     .fstat -> DataFrame, a row per contact, with its frame and time
    read_ene(path)       .ene (this code's or MercuryDPM's header) -> DataFrame
    read_log(path)       impact.log -> DataFrame
    read_json(path)      summary.json, fill.json, release.json -> dict (read_summary(run folder) too)
    read_results(path)   a sweep's results.csv -> DataFrame
    read_table(path)     any blank-separated table with a header line
    read(path)           the reader for the file's extension
Helpers:
    frames(df)                   (time, DataFrame) per frame of read_data's or read_fstat's table
    base_force(fstat_df, wall)   the sum of fn over a wall's contacts per .fstat frame (base: -1)
    peak(log, column)            time and value of the largest F_base (or another column)
"""
from .helpers import Peak, base_force, frames, peak
from .readers import (read, read_data, read_ene, read_fstat, read_json, read_log, read_results, read_summary,
                      read_table)

__all__ = ["read", "read_data", "read_ene", "read_fstat", "read_json", "read_log", "read_results", "read_summary",
           "read_table", "frames", "base_force", "peak", "Peak"]
