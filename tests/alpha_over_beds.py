#!/usr/bin/env python3
"""scripts/alpha-over-beds.py on two made-up fig9 sweeps whose F_max follow Eq. 7 exactly (a = 2, alpha = 1.5 and
1.25, W* = 9 N, the runs' W_star_N = 9 N): every fit, free or held, over all speeds or the sub-range, recovers its
bed's alpha to its printed 3 decimals (exact data: nothing but rounding), and the spread line gives their mean.
Usage: alpha_over_beds.py REPO ANALYSE"""
import os
import re
import subprocess
import sys

from work_folder import work_folder

repo, analyse = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
with work_folder("alpha-beds") as work:
    dirs = []
    for name, alpha in (("bedA", 1.5), ("bedB", 1.25)):
        d = os.path.join(work, name)
        os.makedirs(d)
        with open(os.path.join(d, "results.csv"), "w") as f:
            f.write("sweep,run,status,v_impact_mps,W_star_N,F_max_N\n")
            for v in (0.25, 0.5, 1, 1.5, 2, 3, 4, 5, 7, 10, 12.5, 15):
                f.write(f"fig9,v{v},done,{v},9.0,{2 * v ** alpha + 9.0!r}\n")
        dirs.append((d, alpha))
    r = subprocess.run([sys.executable, os.path.join(repo, "scripts", "alpha-over-beds.py"), "--analyse", analyse]
                       + [d for d, _ in dirs], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for d, alpha in dirs:
        lines = [l for l in r.stdout.splitlines() if l.startswith(os.path.basename(d) + ":")]
        assert len(lines) == 4, r.stdout
        for l in lines:
            got = float(re.search(r"alpha = ([0-9.]+)", l).group(1))
            assert abs(got - alpha) < 1e-3, l  # printed to 3 decimals
    spread = [l for l in r.stdout.splitlines() if l.startswith("over 2 beds")]
    assert len(spread) == 4 and all("alpha = 1.375" in l for l in spread), r.stdout
    # a folder without fig9 runs is refused with one line
    e = subprocess.run([sys.executable, os.path.join(repo, "scripts", "alpha-over-beds.py"), "--analyse", analyse, work],
                       capture_output=True, text=True)
    assert e.returncode != 0 and e.stderr.startswith("error:") and len(e.stderr.strip().splitlines()) == 1, e.stderr
    print("ok: alpha 1.5 and 1.25 recovered by every fit; their mean 1.375; a folder without runs refused")
