#!/usr/bin/python3
"""The redirecting coefficient K = sigma_wall / sigma_base of the paper's Janssen-like model, measured on the walls.

  scripts/wall-stress.py RUN [RUN ...] --out DIR        # impact folders (summary.json, impact.log, impact.fstat)
  scripts/wall-stress.py SWEEP --out DIR [--v0 10,5]    # a sweep folder (results.csv; its rows' dir columns):
                                                        # its table1, ensemble and reduced impacts (--sweeps)

Per .fstat frame of a run: the normal force on each of the five walls (the sum of the wall contacts' fn; the base is
j = -1, the wall y = 0 is -2, x = 0 is -3, y = Y0 is -4, the movable wall x = X is -5, each checked against the
contacts' normals), the vertical friction the four side walls carry, and the stresses

  sigma_base = F_base / (X(t) Y0)         X(t) the movable wall's position at the frame (impact.log's x_wall)
  sigma_wall = F_wall / A_wall            A_wall the wall's wetted area: along the wall, in bins of 10 mm (two grain
                                          diameters), the highest contact point of the frames at rest, summed;
                                          for a level bed this is the wall's width x the bed's height at the wall

and K_wall(t) = sigma_wall / sigma_base for the two y walls, the fixed x wall and the movable wall, and the
friction the side walls mobilise: their upward friction over their normal force (Janssen's mu, here measured).
"At rest" is the mean over the frames before the projectile's first contact (summary.json t_contact_s); "at the peak" is the
frame with the largest base force after the contact (.fstat frames come every --fstat-every steps, so that frame's
F_base can lie a little below F_max, which impact.log samples every step; both are in the CSV).

The movable wall during the impact: its load at the peak against its largest load between contact and peak, and
from impact.log (every step) its displacement at the peak of F_base and the first step after contact at which it
moves (v_wall > 0): a wall that moves, or a load that falls, before the peak leaks stress before it.

For a sweep: per (M_w, v0) the mean and sd over its runs, beside the paper's Eq. 13 K~(eta M_w) (muK = 1.59,
dx0 = 29.8 m, zeta = 102.3, eta = 0.21 1/kg, A = X0 Z0 = 0.01 m^2) and mu_eff K~ with mu_eff = muK / K~(eta 3.49 kg).

Only the .fstat frames up to --window after the peak are read (a table1 run goes on until its wall rests).
Outputs in --out: wall-stress-runs.csv (one row per run), for runs given one by one wall-stress-frames.csv (one
row per frame) and wall-stress-run.png, for a sweep (or several runs) wall-stress-by-mass.csv (per M_w and v0),
wall-stress-by-mass-all-v0.csv (per M_w, every v0 pooled), k-vs-mass.png and movable-wall.png.
"""
import argparse
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "analysis", "python"))
sys.path.insert(0, HERE)  # reportlib: the paper's constants and laws

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from dpmimpact import read_fstat, read_log, read_results, read_summary  # noqa: E402
from reportlib import laws  # noqa: E402
from reportlib.constants import MREF, PAPER, Y0  # noqa: E402

BIN = 0.01  # wetted-area bins along a wall [m]
# wall j in the .fstat -> name, the expected normal (grain into wall), the horizontal coordinate along it
WALLS = {-1: ("base", (0, 0, -1), None), -2: ("y0", (0, -1, 0), "cx"), -3: ("x0", (-1, 0, 0), "cy"),
         -4: ("yY", (0, 1, 0), "cx"), -5: ("mw", (1, 0, 0), "cy")}
SIDES = ["y0", "yY", "x0", "mw"]
LABEL = {"y0": "wall y = 0", "yY": "wall y = Y0", "x0": "fixed wall x = 0", "mw": "movable wall"}


def k_tilde(m):
    """Eq. 13's K~ at M_w = m with the paper's fit (muK, Delta x_0, zeta of Sec. IV A)."""
    return laws.k_tilde(PAPER["muK"], laws.h_of(m, PAPER["dx0"], PAPER["zeta"]))


MU_EFF = PAPER["muK"] / k_tilde(MREF)


class Fail(Exception):
    pass


def wetted_area(c, coord, width):
    """Sum over BIN-wide bins along the wall of the highest contact point in them [m^2]."""
    if c.empty:
        return 0.0
    edges = np.arange(0.0, width + BIN, BIN)
    edges[-1] = max(edges[-1], width)
    k = np.clip(np.digitize(c[coord].to_numpy(), edges) - 1, 0, len(edges) - 2)
    top = pd.Series(c["cz"].to_numpy()).groupby(k).max()
    return float(sum(top[b] * (min(edges[b + 1], width) - edges[b]) for b in top.index))


def fstat_until(path, t_end):
    """read_fstat of the file's frames up to the first one later than t_end (the simulation clock): a run that goes
    on until its wall rests writes a .fstat of a gigabyte, of which the peak needs the first few megabytes."""
    with open(path) as f, tempfile.NamedTemporaryFile("w", suffix=".fstat", delete=False) as tmp:
        header = 0  # lines left of a frame header
        for line in f:
            if line.startswith("#"):
                if header == 0:
                    if float(line.split()[1]) > t_end:
                        break
                    header = 3
                header -= 1
            tmp.write(line)
    try:
        return read_fstat(tmp.name)
    finally:
        os.unlink(tmp.name)


def analyse_run(run, window):
    s = read_summary(run)
    log = read_log(os.path.join(run, "impact.log"))
    lt = log["time"].to_numpy()
    # impact.log and summary.json's t_contact_s are on the simulation clock of the .fstat frames; older runs wrote
    # them from the start of the run (the log's first row 0): shift is what the log's clock lags the frames' by
    shift = 0.0 if abs(lt[0] - s["t_start_s"]) < 0.5 * s["time_step_s"] else s["t_start_s"]
    t_end = shift + s["t_contact_s"] + s["t_peak_s"] + window
    c = fstat_until(os.path.join(run, "impact.fstat"), t_end)
    c = c[c["j"] < 0]
    heads = c.attrs["frames"]
    for j, (name, n, _) in WALLS.items():  # the wall order this script assumes, from the normals written
        w = c[c["j"] == j]
        if not w.empty and not np.allclose(w[["nx", "ny", "nz"]].to_numpy()[0], n, atol=1e-9):
            raise Fail("%s: wall j = %d has normal %s, expected %s (%s)" % (run, j, tuple(
                w[["nx", "ny", "nz"]].to_numpy()[0]), n, name))
    tc = shift + s["t_contact_s"]  # the first contact on the frames' clock
    t_peak_log = s["t_contact_s"] + s["t_peak_s"]  # the peak on impact.log's clock
    times = heads["time"].to_numpy(dtype=float)
    frames = heads["frame"].to_numpy()
    xw = np.interp(times - shift, lt, log["x_wall"].to_numpy())
    fr = pd.DataFrame({"time": times - shift, "x_wall": xw})  # time on impact.log's clock
    # force on the wall: fn along the wall's normal; its vertical friction -ft t_z (t is the force on the grain)
    for j, (name, _, _) in WALLS.items():
        w = c[c["j"] == j]
        fr["F_" + name] = w.groupby("frame")["fn"].sum().reindex(frames, fill_value=0.0).to_numpy()
        up = -(w["ft"] * w["tz"])
        fr["Fz_fric_" + name] = up.groupby(w["frame"]).sum().reindex(frames, fill_value=0.0).to_numpy()
        fr["Fx_" + name] = (w["fn"] * w["nx"] - w["ft"] * w["tx"]).groupby(w["frame"]).sum().reindex(
            frames, fill_value=0.0).to_numpy()
        fr["Fy_" + name] = (w["fn"] * w["ny"] - w["ft"] * w["ty"]).groupby(w["frame"]).sum().reindex(
            frames, fill_value=0.0).to_numpy()
    rest = times < tc
    if not rest.any():
        raise Fail("%s: no .fstat frame before the projectile's contact" % run)
    rest_frames = set(frames[rest])
    cr = c[c["frame"].isin(rest_frames)]
    xr = float(np.mean(xw[rest]))
    area = {}
    for j, (name, _, coord) in WALLS.items():
        if coord:
            area[name] = wetted_area(cr[cr["j"] == j], coord, xr if coord == "cx" else Y0)
            wz = cr[cr["j"] == j]["cz"]
            area[name + "_rect"] = (xr if coord == "cx" else Y0) * (float(wz.max()) if len(wz) else 0.0)
    fr["sigma_base"] = fr["F_base"] / (fr["x_wall"] * Y0)
    for w in SIDES:
        fr["sigma_" + w] = fr["F_" + w] / area[w] if area[w] > 0 else np.nan
        fr["K_" + w] = fr["sigma_" + w] / fr["sigma_base"]
    after = ~rest
    if not after.any():
        raise Fail("%s: no .fstat frame after the projectile's contact" % run)
    ip = int(np.flatnonzero(after)[np.argmax(fr["F_base"].to_numpy()[after])])
    out = dict(run=os.path.abspath(run), wall_mass_kg=s["wall_mass_kg"], v0_mps=s.get("input_v0", np.nan),
               v_impact_mps=s["v_impact_mps"], offset_y_m=s.get("input_offset-y", 0.0),
               weight_N=s["weight_N"], W_star_N=s["W_star_N"], F_max_N=s["F_max_N"],
               t_peak_log_s=t_peak_log, frames_rest=int(rest.sum()), x_wall_rest_m=xr,
               fstat_t_peak_log_s=float(fr["time"][ip]), fstat_F_base_peak_N=float(fr["F_base"][ip]))
    for name in ["base"] + SIDES:
        out["F_%s_rest_N" % name] = float(fr["F_" + name][rest].mean())
        out["F_%s_peak_N" % name] = float(fr["F_" + name][ip])
    out["F_base_rest_sd_N"] = float(fr["F_base"][rest].std(ddof=0))
    out["Fz_friction_rest_N"] = float(sum(fr["Fz_fric_" + w][rest].mean() for w in SIDES))
    side_n = sum(fr["F_" + w] for w in SIDES)
    side_up = -sum(fr["Fz_fric_" + w] for w in SIDES)
    out["mu_mobilised_rest"] = float(side_up[rest].mean() / side_n[rest].mean())  # vertical friction / normal force
    out["mu_mobilised_peak"] = float(side_up[ip] / side_n[ip])
    out["Fx_net_rest_N"] = float(sum(fr["Fx_" + v[0]][rest].mean() for v in WALLS.values()))
    out["Fy_net_rest_N"] = float(sum(fr["Fy_" + v[0]][rest].mean() for v in WALLS.values()))
    for w in SIDES:  # the contacts on the wall at rest: count per frame and the spread of their forces
        j = [k for k, v in WALLS.items() if v[0] == w][0]
        fw = cr[cr["j"] == j]["fn"]
        out["n_%s_rest" % w] = len(fw) / int(rest.sum())
        out["cv_fn_%s_rest" % w] = float(fw.std(ddof=0) / fw.mean()) if len(fw) and fw.mean() > 0 else np.nan
        out["A_%s_m2" % w] = area[w]
        out["A_%s_rect_m2" % w] = area[w + "_rect"]
        out["K_%s_rest" % w] = float(fr["K_" + w][rest].mean())
        out["K_%s_rest_sd" % w] = float(fr["K_" + w][rest].std(ddof=0))
        out["K_%s_peak" % w] = float(fr["K_" + w][ip])
    # the movable wall between contact and peak
    pre = after & (fr["time"].to_numpy() <= fr["time"][ip])
    fpre = fr["F_mw"].to_numpy()[pre]
    k = int(np.argmax(fpre))
    out["F_mw_max_pre_peak_N"] = float(fpre[k])
    out["t_F_mw_max_minus_t_peak_s"] = float(fr["time"].to_numpy()[pre][k] - fr["time"][ip])
    xc = float(np.interp(s["t_contact_s"], lt, log["x_wall"].to_numpy()))
    out["dx_wall_at_peak_m"] = float(np.interp(t_peak_log, lt, log["x_wall"].to_numpy()) - xc)
    moving = (lt >= s["t_contact_s"]) & (log["v_wall"].to_numpy() > 0)
    out["t_wall_moves_minus_t_peak_s"] = float(lt[moving][0] - t_peak_log) if moving.any() else np.nan
    out["wall_moves_before_peak"] = bool(moving.any() and lt[moving][0] < t_peak_log)
    out["dx_wall_end_of_log_m"] = float(log["x_wall"].to_numpy()[-1] - xc)
    return out, fr


def plot_run(fr, r, path):
    fig, ax = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    t = (fr["time"] - r["t_peak_log_s"]) * 1e3
    for name in ["base"] + SIDES:
        ax[0].plot(t, fr["F_" + name], label="F_" + name if name != "base" else "F_base")
    ax[0].set_ylabel("normal force on the wall [N]")
    ax[0].set_yscale("symlog", linthresh=1)
    ax[0].legend(fontsize=8)
    for w in SIDES:
        ax[1].plot(t, fr["K_" + w], label="K, " + LABEL[w])
    ax[1].axvline(0, color="gray", lw=0.8, ls=":")
    ax[1].set_xlabel("t - t_peak(F_base) [ms]")
    ax[1].set_ylabel("K = σ_wall / σ_base")
    ax[1].legend(fontsize=8)
    fig.suptitle("M_w = %g kg, v = %.2f m/s" % (r["wall_mass_kg"], r["v_impact_mps"]))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def by_mass(runs, keys=("wall_mass_kg", "v0_mps")):
    """Mean and sd over the runs of each group: per (M_w, v0), or per M_w over every v0 (keys=("wall_mass_kg",))."""
    rows = []
    for key, g in runs.groupby(list(keys) if len(keys) > 1 else keys[0]):
        key = key if isinstance(key, tuple) else (key,)
        m = key[0]
        row = dict(wall_mass_kg=m, v0_mps=key[1] if len(key) > 1 else "all", n=len(g), K_tilde_eq13=k_tilde(m),
                   mu_eff_K_tilde=MU_EFF * k_tilde(m))
        for w in SIDES:
            for when in ("rest", "peak"):
                v = g["K_%s_%s" % (w, when)]
                row["K_%s_%s_mean" % (w, when)], row["K_%s_%s_sd" % (w, when)] = v.mean(), v.std(ddof=1)
        for col in ("F_max_N", "W_star_N", "mu_mobilised_rest", "mu_mobilised_peak", "F_mw_rest_N", "F_mw_peak_N",
                    "F_mw_max_pre_peak_N", "dx_wall_at_peak_m", "t_wall_moves_minus_t_peak_s"):
            row[col + "_mean"], row[col + "_sd"] = g[col].mean(), g[col].std(ddof=1)
        row["runs_wall_moves_before_peak"] = int(g["wall_moves_before_peak"].sum())
        rows.append(row)
    return pd.DataFrame(rows)


def errorbars(ax, x, y, sd, scale=1.0, **kw):
    """Mean +- sd of the groups whose mean is finite (a wall that never moves has no start time)."""
    x, y, sd = (np.asarray(v, dtype=float) for v in (x, y, sd))
    ok = np.isfinite(y)
    if ok.any():
        ax.errorbar(x[ok], y[ok] * scale, yerr=np.nan_to_num(sd[ok]) * scale, capsize=2, **kw)
    return bool(ok.any())


def finish(ax, masses, drew, empty):
    lo, hi = min(masses), max(masses)
    ax.set_xscale("log")
    ax.set_xlim(lo / 1.2, hi * 1.2)
    ax.set_xlabel("M_w [kg]")
    if drew:
        ax.legend(fontsize=7)
    else:
        ax.text(0.5, 0.5, empty, transform=ax.transAxes, ha="center")


def plot_mass(bm, pooled, out):
    masses = list(bm["wall_mass_kg"])
    ms = np.geomspace(min(masses) / 1.2, max(masses) * 1.2, 100)
    fig, axs = plt.subplots(2, 2, figsize=(11, 8))
    for ax, w in zip(axs.flat, SIDES):
        errorbars(ax, pooled["wall_mass_kg"], pooled["K_%s_rest_mean" % w], pooled["K_%s_rest_sd" % w], fmt="o", ms=5,
                  color="k", mfc="none", label="at rest (every run)")
        for v0, g in bm.groupby("v0_mps"):
            errorbars(ax, g["wall_mass_kg"], g["K_%s_peak_mean" % w], g["K_%s_peak_sd" % w], fmt="^", ms=5,
                              label="at the F_base peak, v0 = %.3g m/s" % v0)
        ax.plot(ms, [k_tilde(m) for m in ms], "k-", lw=1, label="paper Eq. 13 K~")
        ax.plot(ms, [MU_EFF * k_tilde(m) for m in ms], "k--", lw=1, label="μ_eff K~ (μ_eff = %.3f)" % MU_EFF)
        ax.set_title(LABEL[w])
        ax.set_ylabel("K = σ_wall / σ_base (mean ± sd)")
        finish(ax, masses, True, "")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "k-vs-mass.png"), dpi=110)
    plt.close(fig)
    fig, axs = plt.subplots(1, 3, figsize=(14, 4.2))
    drew = [False] * 3
    for v0, g in bm.groupby("v0_mps"):
        lab = "v0 = %.3g m/s" % v0
        drew[0] |= errorbars(axs[0], g["wall_mass_kg"], g["F_mw_peak_N_mean"], g["F_mw_peak_N_sd"], fmt="^",
                             label="at the F_base peak, " + lab)
        drew[0] |= errorbars(axs[0], g["wall_mass_kg"], g["F_mw_max_pre_peak_N_mean"], g["F_mw_max_pre_peak_N_sd"],
                             fmt="v", mfc="none", label="largest between contact and peak, " + lab)
        drew[1] |= errorbars(axs[1], g["wall_mass_kg"], g["dx_wall_at_peak_m_mean"], g["dx_wall_at_peak_m_sd"], 1e6,
                             fmt="o", label=lab)
        drew[2] |= errorbars(axs[2], g["wall_mass_kg"], g["t_wall_moves_minus_t_peak_s_mean"],
                             g["t_wall_moves_minus_t_peak_s_sd"], 1e3, fmt="s", label=lab)
    axs[0].plot(bm["wall_mass_kg"], bm["F_mw_rest_N_mean"], "k.", label="at rest")
    axs[0].set_ylabel("movable wall's load [N]")
    axs[0].set_yscale("symlog", linthresh=0.1)
    axs[1].set_ylabel("wall displacement at the F_base peak [µm]")
    axs[1].set_yscale("symlog", linthresh=0.01)
    axs[2].axhline(0, color="gray", lw=0.8)
    axs[2].set_ylabel("wall starts to move - t_peak [ms]")
    for ax, d in zip(axs, drew):
        finish(ax, masses, d, "the wall does not move after contact")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "movable-wall.png"), dpi=110)
    plt.close(fig)


def sweep_runs(folder, v0s, sweeps):
    res = read_results(os.path.join(folder, "results.csv"))
    res = res[(res["status"] == "done") & res["sweep"].isin(sweeps) & (np.isclose(res["projectile_radius_m"], 0.005))
              & (np.isclose(res["stiffness_Npm"], 1.2e5))]
    if v0s:
        res = res[np.any([np.isclose(res["v0_mps"], v, rtol=1e-3) for v in v0s], axis=0)]
    return [os.path.join(folder, d) for d in res["dir"]]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("inputs", nargs="+", help="impact folders, or one sweep folder (with results.csv)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--window", type=float, default=0.002,
                    help="the .fstat frames read: up to this long after the peak of F_base [s] (default 0.002)")
    ap.add_argument("--v0", help="a sweep's v0 to take, comma-separated [m/s] (default: every v0)")
    ap.add_argument("--sweeps", default="table1,ensemble,reduced",
                    help="the rows of results.csv to take, by their sweep column (default: table1,ensemble,reduced)")
    a = ap.parse_args()
    try:
        v0s = [float(x) for x in a.v0.split(",")] if a.v0 else None
    except ValueError:
        raise Fail("--v0 '%s' is not a comma-separated list of numbers" % a.v0) from None
    sweep = len(a.inputs) == 1 and os.path.exists(os.path.join(a.inputs[0], "results.csv"))
    runs = sweep_runs(a.inputs[0], v0s, a.sweeps.split(",")) if sweep else a.inputs
    if not runs:
        raise Fail("no finished impact of r_p = 5 mm, k = 1.2e5 N/m to read")
    rows, frames = [], []
    for run in runs:  # every run read before anything is written: a bad one leaves no output behind
        r, fr = analyse_run(run, a.window)
        rows.append(r)
        if not sweep:
            fr.insert(0, "run", r["run"])
            frames.append(fr)
        print("%s: M_w = %g kg, v = %.2f m/s: K at rest y0 %.3f yY %.3f x0 %.3f mw %.3f; at the peak %.3f %.3f %.3f "
              "%.3f" % (run, r["wall_mass_kg"], r["v_impact_mps"], *[r["K_%s_rest" % w] for w in SIDES],
                        *[r["K_%s_peak" % w] for w in SIDES]), flush=True)
    os.makedirs(a.out, exist_ok=True)
    if frames:
        plot_run(frames[0], rows[0], os.path.join(a.out, "wall-stress-run.png"))
    runs_df = pd.DataFrame(rows)
    runs_df.to_csv(os.path.join(a.out, "wall-stress-runs.csv"), index=False)
    if frames:
        pd.concat(frames).to_csv(os.path.join(a.out, "wall-stress-frames.csv"), index=False)
    if sweep or len(runs) > 1:
        bm = by_mass(runs_df)
        bm.to_csv(os.path.join(a.out, "wall-stress-by-mass.csv"), index=False)
        pooled = by_mass(runs_df, ("wall_mass_kg",))
        pooled.to_csv(os.path.join(a.out, "wall-stress-by-mass-all-v0.csv"), index=False)
        plot_mass(bm, pooled, a.out)
        for _, g in bm.iterrows():
            print("M_w = %g kg, v0 = %.3g m/s (n = %d): K at rest (mean, sd) %s; at the peak %s; Eq. 13 K~ = %.3f; "
                  "wall moves before the peak in %d runs" % (
                      g["wall_mass_kg"], g["v0_mps"], g["n"],
                      " ".join("%s %.3f %.3f" % (w, g["K_%s_rest_mean" % w], g["K_%s_rest_sd" % w]) for w in SIDES),
                      " ".join("%s %.3f %.3f" % (w, g["K_%s_peak_mean" % w], g["K_%s_peak_sd" % w]) for w in SIDES),
                      g["K_tilde_eq13"], g["runs_wall_moves_before_peak"]))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (Fail, ValueError, OSError, KeyError) as e:
        print("error: %s" % e, file=sys.stderr)
        sys.exit(2)
