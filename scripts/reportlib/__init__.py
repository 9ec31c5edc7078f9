"""The report generator behind scripts/report.py, one module per concept.

generator      Report: the order of the steps (load, fits, checks, figures, report.md and summary.json)
constants      the paper's values, the geometry of Eqs. 8-13, the sweeps, colours
common         the progress log, number parsing and formatting, Table I's nominal v0
stats          Kendall's tau, mean and sd, the chi^2 and Student t survival functions, least squares
laws           the paper's laws (Eqs. 7, 9-13, 17) for the curves
inputs         results.csv, Table I's masses, each run's summary.json, impact.log and impact.data
sweep          the loaded runs by sweep and v0, the colour rank of a mass, the reference run
analyse        the analyse CLI: one call per fit, its JSON read back
fits           the fits of Eqs. 7, 9, 11 and 17 on the sweep
checks         the trend checks (monotonic F_max(M_w), alpha independent of r_p)
ensemble       the ensemble sweep: F_max(M_w) per mass over fills and points, the trend's significance and size
plotting       gnuplot: colours, quoting, data files, rendering, the report's list of figures
fig_snapshots  Fig. 4 from impact.data
fig_force      Figs. 6-7, F_base(t) from impact.log
fig_mass       Figs. 8, 10, 13 and Delta x: against the wall mass
fig_speed      Figs. 9, 11, 12: against the impact speed
fig_ensemble   the ensemble's mean F_max(M_w) with its standard error, every run faint behind
markdown       report.md, one method per section
summary        summary.json

Report combines the parts as mixins: each module's class holds the methods of one concept and works on the state
that Report.__init__ and SweepData.load set up (args, paths, runs, fits, checks, figures, notes).
"""
