"""The report generator behind scripts/report.py, one module per concept.

constants   the paper's values, the geometry of Eqs. 8-13, the sweeps, results.csv's columns, colours
common      the progress log, number parsing and formatting, Table I's nominal v0
stats       Kendall's tau, mean and standard deviation, the chi^2 survival function
laws        the paper's laws (Eqs. 7, 9-13, 17) for the curves
inputs      results.csv, Table I's masses, each run's summary.json, impact.log and impact.data
analyse     the fits through the project's analyse CLI
plotting    gnuplot: colours, quoting, data files, rendering, the record of a figure
"""
