#!/usr/bin/env python3
"""scripts/release-vs-eq9.py on a made-up sweep of three releases from one bed: a heavy wall that stays (its first
F_push is the bed's push at rest), and two that slide. Checks the push at rest, the critical mass
M_c = sqrt(F_rest / (eta g)), the threshold eta M_w^2 g, and the paper's Eq. 9 at 0.4655 kg (about 1.35 mm, as the
paper's fit gives); exact arithmetic on the given inputs, so the tolerance is rounding (1e-9 relative)."""
import csv
import json
import math
import os
import subprocess
import sys

from work_folder import work_folder

repo = os.path.abspath(sys.argv[1])
with work_folder("release-eq9") as work:
    for mass, push, dx in ((3.4914, 3.5, 0.0), (0.4655, 1.2, 0.115), (0.2606, 0.9, 0.27)):
        d = os.path.join(work, "sweep", "releases", f"seed1-{mass:g}")
        os.makedirs(d)
        json.dump({"input_wall-mass": mass, "dx_final_m": dx, "F_wall_N": 0.1, "F_base_N": 9.0},
                  open(os.path.join(d, "release.json"), "w"))
        with open(os.path.join(d, "release-wall.log"), "w") as f:
            f.write("# release of the movable wall\n          time dx_wall v_wall F_push sliding\n")
            f.write(f"0.62 0 0 {push} 0\n0.72 {dx} 0 {push / 2} 0\n")
    r = subprocess.run([sys.executable, os.path.join(repo, "scripts", "release-vs-eq9.py"), os.path.join(work, "sweep"),
                        "--out", os.path.join(work, "out")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rows = {float(x["wall_mass_kg"]): x for x in csv.DictReader(open(os.path.join(work, "out", "releases.csv")))}
    close = lambda a, b: abs(a - b) <= 1e-9 * abs(b)
    for m, x in rows.items():
        assert close(float(x["F_rest_N"]), 3.5), x  # the still wall's first push, for every wall of the bed
        assert close(float(x["M_c_kg"]), math.sqrt(3.5 / (0.21 * 9.8))), x
        assert close(float(x["threshold_N"]), 0.21 * m * m * 9.8), x
    eq9 = float(rows[0.4655]["dx_eq9_m"])
    assert 1.3e-3 < eq9 < 1.4e-3, eq9  # 29.8 m exp(-102.3 x 0.21 x 0.4655) = 1.35 mm
    assert "M_c = 1.304 kg" in r.stdout, r.stdout
    # 3.4914 kg agrees (0 against Eq. 9's 8e-32 m: both below the floor); 0.4655 kg (0.115 m against 1.35 mm) and
    # 0.2606 kg (0.27 m against 0.11 m, a factor of 2.45) do not
    assert "1 of 3 masses agree" in r.stdout, r.stdout
    # --at 0.05: each wall halfway along its log's straight line from 0 to its slide
    r = subprocess.run([sys.executable, os.path.join(repo, "scripts", "release-vs-eq9.py"), os.path.join(work, "sweep"),
                        "--at", "0.05", "--out", os.path.join(work, "at")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    at = {float(x["wall_mass_kg"]): float(x["dx_release_m"]) for x in csv.DictReader(open(os.path.join(work, "at",
                                                                                                         "releases.csv")))}
    assert close(at[0.4655], 0.0575) and close(at[0.2606], 0.135) and at[3.4914] == 0, at
    # a second reading: the walls released with a static ratio s = 4 (release.json wall_static_ratio) and eta = 0.42
    # 1/kg (release --eta), one bed whose heavy wall stays and whose 0.2606 kg wall slides 0.2 m (within a factor of 2
    # of Eq. 9's 0.11 m, which stays the paper's, for its eta = 0.21 1/kg)
    for mass, dx in ((3.4914, 0.0), (0.2606, 0.2)):
        d = os.path.join(work, "static4", "releases", f"seed1-{mass:g}")
        os.makedirs(d)
        json.dump({"input_wall-mass": mass, "dx_final_m": dx, "F_wall_N": 0.1, "F_base_N": 9.0,
                   "wall_static_ratio": 4.0, "input_eta": 0.42}, open(os.path.join(d, "release.json"), "w"))
        with open(os.path.join(d, "release-wall.log"), "w") as f:
            f.write("0.62 0 0 3.5 0\n")
    r = subprocess.run([sys.executable, os.path.join(repo, "scripts", "release-vs-eq9.py"), os.path.join(work, "sweep"),
                        os.path.join(work, "static4"), "--out", os.path.join(work, "out")], capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    rows = [x for x in csv.DictReader(open(os.path.join(work, "out", "releases.csv"))) if x["static_ratio"] == "4.0"]
    assert len(rows) == 2, rows
    for x in rows:
        m = float(x["wall_mass_kg"])
        assert close(float(x["static_threshold_N"]), 4 * 0.42 * m * m * 9.8), x
        assert close(float(x["M_c_kg"]), math.sqrt(3.5 / (4 * 0.42 * 9.8))), x  # M_c falls as 1/sqrt(s eta)
    assert "static4: 2 of 2 masses agree" in r.stdout, r.stdout
    # a sweep folder without releases is refused with one line
    e = subprocess.run([sys.executable, os.path.join(repo, "scripts", "release-vs-eq9.py"), work], capture_output=True,
                       text=True)
    assert e.returncode != 0 and e.stderr.strip().startswith("error:") and len(e.stderr.strip().splitlines()) == 1, e
    print("ok: F_rest, M_c, thresholds, Eq. 9 and its agreement from three releases and a second reading; no releases "
          "refused")
