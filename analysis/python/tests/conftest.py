"""Shared set-up of the dpmimpact tests: the project's programs from $DPM_BUILD, and one short impact shared by every
test of a run (run_tests.sh gives them a temporary folder of their own, removed when every test passes)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent.parent
sys.path.insert(0, str(HERE.parent))  # the package, also when PYTHONPATH does not name analysis/python

# The shared impact: the shipped released bed, the reference case (M_w = 3.4914 kg, v0 = 10 m/s), stopped 2 ms
# after the peak; .fstat every 100 steps, .data every 1000 (before and after the projectile is placed).
SHORT_IMPACT = ["--after-peak", "0.002", "--fstat-every", "100", "--data-every", "1000", "--threads", "1"]


@pytest.fixture(scope="package")
def build_dir():
    """The folder of the project's programs: $DPM_BUILD (the ctest sets it), else the repository's build/."""
    d = Path(os.environ.get("DPM_BUILD") or REPO / "build")
    if not (d / "impact").is_file():
        pytest.fail("no impact program in %s: set DPM_BUILD to the build folder" % d)
    return d


@pytest.fixture(scope="package")
def short_run(build_dir, tmp_path_factory):
    """The folder of one short impact (impact.log, .fstat, .ene, .data, summary.json), made once per test run."""
    out = tmp_path_factory.mktemp("impact") / "run"
    cmd = [str(build_dir / "impact"), "--out", str(out)] + SHORT_IMPACT
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
    if p.returncode != 0:
        pytest.fail("%s exited with status %d:\n%s" % (" ".join(cmd), p.returncode, p.stdout[-2000:]))
    return out


@pytest.fixture(scope="package")
def fill_json():
    """The shipped fill's summary (its N grains are the bed of data/released-3.4914.restart)."""
    with open(REPO / "data" / "fill.json") as fh:
        return json.load(fh)
