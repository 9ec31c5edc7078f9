#!/usr/bin/env python3
"""The sweep's ETA (drivers/sweep.py eta_seconds) on the table1 runs, before and after runs have finished.

- Before any impact has finished, an impact costs its lower bound of steps at the measured step rate: the reference
  impact M3.4914-v10 (5 ms at rest, the peak 1.5 ms after contact, 20 ms after it, 1 ms at rest; dt = 1.1 us) is
  25 000 steps, a table1 impact with 3 ms after the peak 9 545; at 1 000 steps/s the 108 impacts and 27 releases
  (each 100 s, as finished ones took) shared by two jobs give the sum / 2 to 1e-9.
- Once impacts of a sweep have finished, the others of that sweep cost their mean.
Usage: sweep_eta.py REPO
"""
import os
import sys

sys.path.insert(0, os.path.join(sys.argv[1], "drivers"))
import sweep  # noqa: E402

tasks = sweep.build_tasks(["table1"], "/nonexistent-sweep", "/nonexistent-bed", 0.02)
impacts = [t for t in tasks if t.kind == "impact"]
releases = [t for t in tasks if t.kind == "release"]
ref = next(t for t in impacts if t.name == "table1/M3.4914-v10")
other = next(t for t in impacts if t.name == "table1/M3.4914-v5")
assert abs(sweep.impact_steps(ref) - 25000) < 1e-6, sweep.impact_steps(ref)
assert abs(sweep.impact_steps(other) - 9545.4545) < 1e-3, sweep.impact_steps(other)
durations = {("release", None): [100.0], (None, None): [100.0]}
eta = sweep.eta_seconds(tasks, [], durations, 2, 0.0, step_rate=1000.0)
expected = (100.0 * len(releases) + sum(sweep.impact_steps(t) for t in impacts) / 1000.0) / 2
assert abs(eta - expected) < 1e-9 * expected, (eta, expected)
durations[("impact", "table1")] = [7.0, 9.0]
eta = sweep.eta_seconds(impacts, [], durations, 2, 0.0, step_rate=1000.0)
assert abs(eta - 8.0 * len(impacts) / 2) < 1e-9, eta
print(f"ok: ETA {expected:.0f} s from the step rate before any impact finished, then the sweep's mean")
