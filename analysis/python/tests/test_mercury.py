"""MercuryDPM's layouts (hand-written samples in data/, see data/README.md): every column where it belongs."""
from pathlib import Path

import numpy as np
import pytest

import dpmimpact as dpm

DATA = Path(__file__).resolve().parent / "data"


def test_data_3d():
    d = dpm.read_data(DATA / "mercury3d.data")
    assert d.attrs["dimension"] == 3
    assert list(d.columns) == ["frame", "time", "id", "x", "y", "z", "vx", "vy", "vz", "r", "ox", "oy", "oz", "wx",
                               "wy", "wz", "info"]
    heads = d.attrs["frames"]
    assert heads["time"].tolist() == [0, 0.001] and heads["N"].tolist() == [2, 2]
    assert heads.loc[0, ["xmax", "ymax", "zmax"]].tolist() == [0.1, 0.16, 0.2]
    last = d[d.frame == 1]
    assert last["z"].tolist() == [0.0025, 0.09] and last["vz"].tolist() == [-0.25, -10]
    assert last["ox"].tolist() == [0.1, 0] and last["wz"].tolist() == [1.25, 0]
    assert d["info"].tolist() == [0, 1, 0, 1]
    assert [(t, len(p)) for t, p in dpm.frames(d)] == [(0, 2), (0.001, 2)]


def test_data_2d():
    d = dpm.read_data(DATA / "mercury2d.data")
    assert d.attrs["dimension"] == 2
    assert list(d.columns) == ["frame", "time", "id", "x", "y", "vx", "vy", "r", "theta", "wz", "info"]
    heads = d.attrs["frames"]
    assert heads.loc[1, ["time", "N", "xmin", "ymin", "xmax", "ymax"]].tolist() == [0.5, 3, 0, 0, 0.1, 0.2]
    assert np.isnan(heads.loc[1, "zmax"])
    f1 = d[d.frame == 1]
    assert f1["y"].tolist() == [0.0029, 0.0031, 0.09]
    assert f1["theta"].tolist() == [0, 0.25, 0.5] and f1["wz"].tolist() == [0, -1, 3]
    assert (d["info"] == 1).sum() == 2


def test_data_refuses_mixed_dimensions(tmp_path):
    p = tmp_path / "mixed.data"
    p.write_text((DATA / "mercury3d.data").read_text().splitlines()[0] + "\n" +
                 "\n".join((DATA / "mercury3d.data").read_text().splitlines()[1:3]) + "\n" +
                 "1 0.5 0 0 0.1 0.2\n0.01 0.003 0 -1 0.003 0 0 0\n")
    with pytest.raises(ValueError, match=r"mixed\.data line 4: expected a frame header"):
        dpm.read_data(p)


def test_fstat():
    f = dpm.read_fstat(DATA / "mercury.fstat")
    heads = f.attrs["frames"]
    assert heads["time"].tolist() == [0.2, 0.3, 0.4]
    assert heads.loc[0, ["rmin", "rmax"]].tolist() == [0.002, 0.003]
    assert f["frame"].tolist() == [0, 0, 0, 0, 0, 2, 2]
    assert f["i"].dtype.kind == "i" and f["j"].tolist() == [1, 0, -1, -1, -2, -1, -1]
    assert f["deltat"].tolist()[:2] == [2e-06, 2e-06]  # MercuryDPM's sign dropped: the spring's length
    assert f.loc[4, ["fn", "nx", "tz"]].tolist() == [4, 1, 0]
    # the frame without contacts is a frame, of zero force
    assert [(t, len(c)) for t, c in dpm.frames(f)] == [(0.2, 5), (0.3, 0), (0.4, 2)]
    F = dpm.base_force(f)
    assert F.name == "F_base" and F.index.tolist() == [0.2, 0.3, 0.4]
    assert F.tolist() == [3.75, 0, 2.875]
    assert dpm.base_force(f, compressive_only=True).tolist() == [3.75, 0, 3]
    assert dpm.base_force(f, wall=-2).tolist() == [4, 0, 0]
    with pytest.raises(ValueError, match="particle index"):
        dpm.base_force(f, wall=0)
    # without the frame headers (a filtered copy loses attrs): only the frames with rows are known
    g = f.copy()
    g.attrs = {}
    assert dpm.base_force(g).tolist() == [3.75, 2.875]


def test_ene_old_header():
    e = dpm.read_ene(DATA / "mercury.ene")
    assert list(e.columns) == ["time", "gravitEnergy", "traKineticEnergy", "rotKineticEnergy", "elasticEnergy",
                               "centerOfMassX", "centerOfMassY", "centerOfMassZ"]
    assert e["traKineticEnergy"].tolist() == [0, 0.01] and e["centerOfMassZ"].tolist() == [0.04, 0.039]


def test_read_by_extension():
    assert dpm.read(DATA / "mercury.ene").shape == (2, 8)
    assert len(dpm.read(DATA / "mercury.fstat")) == 7
    with pytest.raises(ValueError, match=r"README\.md: no reader for '\.md' files"):
        dpm.read(DATA / "README.md")
