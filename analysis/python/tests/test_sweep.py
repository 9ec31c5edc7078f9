"""results.csv as drivers/sweep.py writes it (its own writer, on the shared short impact), and the example script."""
import importlib.util
import json
import subprocess
import sys

import pytest

import dpmimpact as dpm
from .conftest import REPO


def _sweep_module():
    spec = importlib.util.spec_from_file_location("sweep", REPO / "drivers" / "sweep.py")
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


@pytest.fixture(scope="module")
def sweep_dir(short_run, tmp_path_factory):
    """A sweep folder whose results.csv the sweep runner's own writer made: the short impact done, one run failed."""
    sw = _sweep_module()
    out = short_run.parent
    meta = {"sweep": "table1", "run": "M3.4914_v10.0000", "wall_mass_kg": 3.4914, "v0_mps": 10.0}
    done = sw.Task("impact", "impact", str(short_run), ["--from", str(REPO / "data" / "released-3.4914.restart")],
                   meta=meta)
    failed = sw.Task("impact2", "impact", str(out / "failed"), ["--from", "x"],
                     meta=dict(meta, run="M0.1000_v10.0000", wall_mass_kg=0.1))
    failed.status = "failed"
    sw.write_results(str(out), [done, failed])
    return out


def test_results(sweep_dir, short_run):
    r = dpm.read_results(sweep_dir)
    s = json.loads((short_run / "summary.json").read_text())
    assert r["status"].tolist() == ["done", "failed"]
    assert r["dir"].tolist() == ["run", "failed"]
    ok = r.iloc[0]
    # the writer prints the summary's doubles in full (repr), so they come back bit for bit
    for c in ("F_max_N", "W_star_N", "t_peak_s", "t_contact_s", "dx_max_m", "v_impact_mps", "time_step_s"):
        assert ok[c] == s[c], c
    assert ok["threads"] == 1 and ok["wall_mass_kg"] == s["wall_mass_kg"]
    assert r.iloc[1].isna()["F_max_N"] and r.iloc[1]["wall_mass_kg"] == 0.1
    assert r["F_max_N"].dtype.kind == "f"


def test_example_script(sweep_dir, short_run, tmp_path):
    out = tmp_path / "figs"
    script = REPO / "analysis" / "python" / "examples" / "plot_impact.py"
    p = subprocess.run([sys.executable, str(script), str(short_run), "--sweep", str(sweep_dir), "--out", str(out)],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    assert p.returncode == 0, p.stdout
    for name in ("force_vs_time.png", "fmax_vs_mass.png"):
        b = (out / name).read_bytes()
        assert b[:8] == b"\x89PNG\r\n\x1a\n" and len(b) > 5000, name
    # a sweep without a done run is refused in one line, with status 2
    (tmp_path / "empty").mkdir()
    (tmp_path / "empty" / "results.csv").write_text("sweep,run,status,wall_mass_kg,v0_mps,F_max_N,dir\n")
    p = subprocess.run([sys.executable, str(script), str(short_run), "--sweep", str(tmp_path / "empty"),
                        "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "no run that is done" in p.stderr
