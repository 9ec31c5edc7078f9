#!/usr/bin/env python3
"""scripts/friction-readings.py on two made-up ensemble sweeps (two fills, two masses, two impact points each):
- the slide per mass against Eq. 9: a held heavy wall agrees (0 against 8e-32 m, both below the floor), a light wall
  sliding 0.2 m agrees with Eq. 9's 0.11 m in one reading and 0.3 m (a factor of 2.7) does not in the other;
- F_max: the mean over the runs, its standard error from the two release means, the difference paired with the
  heaviest wall on the same fill and point, and how many pairs are negative.
The inputs are exact decimals and the statistics simple sums, so the tolerance is rounding (1e-9 relative).
Bad input (no '=', a folder without releases) is refused with one line on stderr."""
import csv
import json
import os
import subprocess
import sys

from work_folder import work_folder

repo = os.path.abspath(sys.argv[1])
sys.path.insert(0, os.path.join(repo, "drivers"))
import sweep  # noqa: E402  the runner's results.csv columns

script = os.path.join(repo, "scripts", "friction-readings.py")
close = lambda a, b: abs(a - b) <= 1e-9 * max(abs(b), 1e-12)
# F_max per (mass, fill, point): the light wall is 10 N lower on fill 1 and 4 N higher on fill 2, at both points
FMAX = {(3.4914, 1, 0.0): 150.0, (3.4914, 1, 0.005): 140.0, (3.4914, 2, 0.0): 160.0, (3.4914, 2, 0.005): 130.0,
        (0.2606, 1, 0.0): 140.0, (0.2606, 1, 0.005): 130.0, (0.2606, 2, 0.0): 164.0, (0.2606, 2, 0.005): 134.0}


def make_sweep(root, light_slide):
    for seed in (1, 2):
        for mass, dx in ((3.4914, 0.0), (0.2606, light_slide)):
            d = os.path.join(root, "releases", f"seed{seed}-{mass:g}")
            os.makedirs(d)
            json.dump({"input_wall-mass": mass, "dx_final_m": dx, "F_wall_N": 0.1, "F_base_N": 9.0},
                      open(os.path.join(d, "release.json"), "w"))
            with open(os.path.join(d, "release-wall.log"), "w") as f:
                f.write("0.62 0 0 3.5 0\n")
    with open(os.path.join(root, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, sweep.COLUMNS)
        w.writeheader()
        for (mass, seed, dy), fmax in FMAX.items():
            row = {c: "" for c in sweep.COLUMNS}
            row.update(sweep="ensemble", run=f"seed{seed}/M{mass:g}-v10-y{dy}", status="done", fill_seed=seed,
                       offset_y_m=dy, wall_mass_kg=mass, v0_mps=10.0, h0_m=0.2, F_max_N=fmax, W_star_N=9.4,
                       dx_release_m=0.0 if mass > 1 else light_slide, dir=f"ensemble/seed{seed}/M{mass:g}-{dy}")
            w.writerow(row)


with work_folder("friction-readings") as work:
    make_sweep(os.path.join(work, "a"), 0.2)
    make_sweep(os.path.join(work, "b"), 0.3)
    r = subprocess.run([sys.executable, script, f"near={work}/a", f"far={work}/b", "--out", f"{work}/out"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "**near**: 2 of 2 masses agree with Eq. 9" in r.stdout, r.stdout
    assert "**far**: 1 of 2 masses agree with Eq. 9" in r.stdout, r.stdout
    rows = {(x["reading"], float(x["wall_mass_kg"])): x for x in csv.DictReader(open(f"{work}/out/readings.csv"))}
    light, heavy = rows[("near", 0.2606)], rows[("near", 3.4914)]
    assert close(float(heavy["F_max_N"]), 145.0) and close(float(light["F_max_N"]), 142.0), (heavy, light)
    # release means of the light wall: 135 and 149 N; s.e. = sd / sqrt(2) = |149 - 135| / 2 = 7
    assert close(float(light["F_max_se_N"]), 7.0), light
    # paired: -10, -10 (fill 1), +4, +4 (fill 2): mean -3, s.e. of the per-fill means |4 - (-10)| / 2 = 7, 2 negative
    assert close(float(light["paired_diff_N"]), -3.0) and close(float(light["paired_diff_se_N"]), 7.0), light
    assert light["pairs"] == "4" and light["pairs_negative"] == "2", light
    assert os.path.getsize(f"{work}/out/readings.png") > 0
    for bad in (["nolabel"], [f"x={work}"]):
        e = subprocess.run([sys.executable, script] + bad + ["--out", f"{work}/bad"], capture_output=True, text=True)
        assert e.returncode != 0 and e.stderr.strip().startswith("error:"), e
        assert len(e.stderr.strip().splitlines()) == 1 and not os.path.exists(f"{work}/bad"), e
print("ok: agreement with Eq. 9 per reading, F_max mean, s.e. and the paired difference; bad input refused")
