"""The readers on a real short impact, checked against what the C++ side computed and wrote (summary.json)."""
import numpy as np
import pytest

import dpmimpact as dpm


@pytest.fixture(scope="module")
def run(short_run):
    return {
        "dir": short_run,
        "log": dpm.read_log(short_run / "impact.log"),
        "fstat": dpm.read_fstat(short_run / "impact.fstat"),
        "summary": dpm.read_summary(short_run),
    }


def test_peak_is_summary_F_max(run):
    # impact.log prints F_base to 9 significant digits and summary.json prints F_max_N in full: they agree to half
    # a unit of the 9th digit, at most 5e-9 relative
    s, p = run["summary"], dpm.peak(run["log"])
    assert p.value == pytest.approx(s["F_max_N"], rel=5e-9, abs=0)
    assert "%.9g" % p.value == "%.9g" % s["F_max_N"]
    # t_peak_s is counted from first contact; the log and t_contact_s on the simulation clock (half a time step
    # for rounding)
    assert abs(p.time - s["t_contact_s"] - s["t_peak_s"]) <= 0.5 * s["time_step_s"]
    assert s["input_after-peak"] == 0.002
    # the clipped column has the same peak here (no tensile base contact at the peak)
    assert dpm.peak(run["log"], "F_base_clipped").value == pytest.approx(s["F_max_clipped_N"], rel=5e-9, abs=0)


def _log_rows_at(log, times):
    """The log row of each .fstat frame time but the last: both carry the simulation clock; the log holds every
    step, the .fstat every 100th, so each frame has a row of its own step, but for the final frame, the state the
    run ends in, written one step after the log's last row."""
    lt = log["time"].to_numpy()
    k = np.searchsorted(lt, times - 1e-10)
    assert (k[:-1] < len(lt)).all() and k[-1] == len(lt)
    k = k[:-1]
    # the same step: the times agree to their printing (the .fstat's 9 significant digits of a time below 1 s)
    assert np.abs(lt[k] - times[:-1]).max() < 1e-8
    return k


def test_base_force_from_fstat_equals_log(run):
    # Tolerance 1e-7 relative (of max(1 N, |F|)): both are the same step's forces; the .fstat prints each contact's
    # fn to 10 significant digits and the log their sum to 9, and about a hundred base contacts' roundings add up
    # far below 1e-7. A wrong wall, sign or frame would be off by whole newtons.
    log, f, s = run["log"], run["fstat"], run["summary"]
    F = dpm.base_force(f)
    assert len(F) == len(f.attrs["frames"]) > 10
    k = _log_rows_at(log, F.index.to_numpy())
    for column, fs in (("F_base", F), ("F_base_clipped", dpm.base_force(f, compressive_only=True))):
        ref = log[column].to_numpy()[k]
        rel = np.abs(fs.to_numpy()[:-1] - ref) / np.maximum(1.0, np.abs(ref))
        assert rel.max() < 1e-7, column
    # the force varies (the peak lies among the saved frames' span), so the comparison is not of constants
    assert F.max() > 5 * s["W_star_N"]
    # the first frame is at rest: its base force is W* to the rest window's scatter (a few per cent at most)
    assert F.iloc[0] == pytest.approx(s["W_star_N"], rel=0.05)


def test_fstat_frames(run):
    f, s = run["fstat"], run["summary"]
    heads = f.attrs["frames"]
    # the header prints the time to 10 significant digits (0.6853 for 0.68529999999...)
    assert heads["time"].iloc[0] == pytest.approx(s["t_start_s"], abs=1e-9)
    steps = np.diff(heads["time"].to_numpy()) / s["time_step_s"]
    assert np.allclose(steps[:-1], 100, atol=1e-3)  # --fstat-every 100, and the final state when the run ends
    assert 0 < steps[-1] <= 100 + 1e-3
    assert set(np.unique(f["j"])) <= {-1, -2, -3, -4, -5, -6}  # the impact writes wall contacts only
    assert (f["time"].to_numpy() == heads["time"].to_numpy()[f["frame"].to_numpy()]).all()
    seen = [t for t, _ in dpm.frames(f)]
    assert seen == list(heads["time"])
    # the box of the header: X0 = 0.1 m (the movable wall at rest before the impact), Y0 = 0.16 m
    assert heads[["xmin", "ymin", "zmin"]].iloc[0].tolist() == [0, 0, 0]
    assert heads[["xmax", "ymax"]].iloc[0].tolist() == [0.1, 0.16]
    # normals are unit vectors, the base's (grain into wall) pointing down
    base = f[f.j == -1]
    assert np.allclose(base[["nx", "ny", "nz"]].to_numpy(), [0, 0, -1])
    assert (f["deltat"] >= 0).all()


def test_data_particle_counts(run, fill_json):
    # summary.json carries no particle count: the bed is the shipped fill's N grains (data/fill.json), joined by
    # the projectile (info 1) once it is placed at t_place_s
    d, s = dpm.read_data(run["dir"] / "impact.data"), run["summary"]
    heads = d.attrs["frames"]
    assert len(heads) >= 3 and d.attrs["dimension"] == 3
    placed = s["t_place_s"]
    assert (heads["time"] < placed).any() and (heads["time"] > placed).any()
    for (t, p), n in zip(dpm.frames(d), heads["N"]):
        assert len(p) == n
        assert (p["info"] != 1).sum() == fill_json["N"]
        assert (p["info"] == 1).sum() == (1 if t > placed else 0)
        assert (p["id"].to_numpy() == np.arange(n)).all()
    # the projectile's radius, and grains' radii within the fill's range
    assert d[d["info"] == 1]["r"].unique().tolist() == [s["input_projectile-radius"]]
    g = d[d["info"] != 1]
    assert g["r"].min() >= fill_json["input_r-min"] and g["r"].max() <= fill_json["input_r-max"]


def test_ene(run):
    e, s = dpm.read_ene(run["dir"] / "impact.ene"), run["summary"]
    assert list(e.columns[:8]) == ["time", "gravitEnergy", "traKineticEnergy", "rotKineticEnergy", "elasticEnergy",
                                   "centerOfMassX", "centerOfMassY", "centerOfMassZ"]
    assert e["time"].iloc[0] == pytest.approx(s["t_start_s"], abs=1e-9)
    assert e["time"].is_monotonic_increasing
    # the bed at rest until the projectile is placed with 0.5 m v_place^2; the .ene's rows are 100 steps apart and
    # the first contact comes 9 steps after placement, so the largest saved kinetic energy lies somewhat below it
    m = 7850 * 4 / 3 * np.pi * s["input_projectile-radius"] ** 3
    ek = 0.5 * m * s["v_place_mps"] ** 2
    before = e["time"] < s["t_place_s"]
    assert before.any() and e.loc[before, "traKineticEnergy"].max() < 1e-6 * ek
    assert 0.9 * ek < e["traKineticEnergy"].max() < ek
