#!/usr/bin/env python3
"""Reduces the runs of scripts/validate-liggghts.sh: the same estimators applied to both codes' per-step traces.

Usage: python3 scripts/validate-liggghts.py OUT [--check]
         OUT/<mode>-v<v0>/ours/impact.log   this code (time F_base F_base_clipped x_wall v_wall z_p vz_p)
         OUT/<mode>-v<v0>/liggghts/fbase.txt LIGGGHTS (time F_base z_p vz_p fz_p), from scripts/liggghts/in.validate
       python3 scripts/validate-liggghts.py OUT --plot PNG   the F_base(t) overlay of both codes and their
         difference step by step (matplotlib)
Writes OUT/validation.csv and prints it as a Markdown table. Estimators (the same for both traces):
  W*      mean F_base over the rows at rest before the projectile is placed (5 ms: this code's definition)
  contact the first row where the projectile's acceleration departs from free fall by more than 5 % of g
  F_max   the largest F_base from the contact row on; t_peak its time after the contact row
With --check, exits 1 when a case differs beyond TOLERANCES (their reasons in docs/validation.md).
"""
import csv
import glob
import math
import os
import sys

G = 9.8
# relative tolerances, |LIGGGHTS / this code - 1| (docs/validation.md, "Tolerances")
TOLERANCES = {"W*": 0.001, "F_max": 0.01, "t_peak": 0.03}
# the traces step by step: the largest |F_base difference| at rest [N], and over TRACE_STEPS steps from 5 steps before
# the contact, relative to F_max (a damping mode mapped wrongly gives 0.014 N and 1e-3)
REST_TOLERANCE, TRACE_TOLERANCE, TRACE_STEPS = 0.005, 2e-4, 500
WALL_MAX_DISPLACEMENT = 1e-6  # m: the movable wall of this code must stay put for the comparison to be fair


def rows(path, ncol):
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = line.split()
            if len(v) < ncol or v[0] == "time":  # impact.log repeats its header at the placement
                continue
            out.append([float(x) for x in v[:ncol]])
    return out


def reduce(time, force, vz, first):
    placed = next(i for i, v in enumerate(vz) if math.isfinite(v))
    rest = force[first:placed]  # the window (t0, t0 + 5 ms]: rows after the state the run starts from
    w_star = sum(rest) / len(rest)
    contact = None
    for k in range(placed + 1, len(vz)):
        a = (vz[k] - vz[k - 1]) / (time[k] - time[k - 1])
        if abs(a + G) > 0.05 * G:
            contact = k
            break
    if contact is None:
        raise SystemExit(f"error: no contact in a trace of {len(time)} rows")
    peak = max(range(contact, len(force)), key=lambda i: force[i])
    return {"W*": w_star, "rest_rows": len(rest), "t_contact": time[contact], "F_max": force[peak],
            "t_peak": time[peak] - time[contact], "v_place": -vz[placed], "z_place": None, "contact": contact,
            "placed": placed}


def ours(case):
    r = rows(os.path.join(case, "ours", "impact.log"), 7)
    time, force, xw, vz = [x[0] for x in r], [x[1] for x in r], [x[3] for x in r], [x[6] for x in r]
    red = reduce(time, force, vz, 1)  # impact.log's first row is the initial state (t0)
    red["wall_dx"] = max(abs(x - xw[0]) for x in xw)
    zp = [x[5] for x in r]
    red["z_place"] = next(z for z in zp if math.isfinite(z))
    red["rest_trace"] = force[1:red["placed"]]
    return red, time, force


def liggghts(case):
    r = rows(os.path.join(case, "liggghts", "fbase.txt"), 5)
    time, force, zp, vz = [x[0] for x in r], [x[1] for x in r], [x[2] for x in r], [x[3] for x in r]
    red = reduce(time, force, vz, 0)  # fix print's first row is after the first step
    with open(os.path.join(case, "liggghts", "log")) as f:
        for line in f:
            if line.startswith("placement:"):
                red["z_place"] = float(line.split("at z = ")[1].split()[0])
                red["v_place"] = float(line.split("with v = ")[1].split()[0])
    red["rest_trace"] = force[:red["placed"]]
    return red, time, force


def trace_differences(a, fa, b, fb):
    """The largest |F_base difference| at rest (step by step: impact.log row i is fix print row i - 1) and over
    TRACE_STEPS steps from 5 steps before each code's own contact row, relative to this code's F_max."""
    n = min(len(a["rest_trace"]), len(b["rest_trace"]))
    rest = max(abs(a["rest_trace"][i] - b["rest_trace"][i]) for i in range(n))
    ca, cb = a["contact"] - 5, b["contact"] - 5
    m = min(TRACE_STEPS, len(fa) - ca, len(fb) - cb)
    trace = max(abs(fa[ca + i] - fb[cb + i]) for i in range(m)) / a["F_max"]
    return rest, trace


def cases(out):
    found = []
    for case in glob.glob(os.path.join(out, "*-v*")):
        if not os.path.isdir(case):
            continue
        mode, v0 = os.path.basename(case).rsplit("-v", 1)
        found.append((mode, float(v0), case))
    order = {"constant": 0, "reduced-mass": 1}
    return sorted(found, key=lambda c: (order.get(c[0], 9), c[1]))


def table(out, check):
    header = ["damping", "v0_mps", "v_place_ours", "v_place_liggghts", "z_place_ours", "z_place_liggghts",
              "Wstar_ours_N", "Wstar_liggghts_N", "Wstar_ratio", "Fmax_ours_N", "Fmax_liggghts_N", "Fmax_ratio",
              "tpeak_ours_ms", "tpeak_liggghts_ms", "tpeak_ratio", "rest_max_dF_N", "trace_max_dF_over_Fmax",
              "wall_dx_ours_m", "wall_clock_ours_s",
              "wall_clock_liggghts_s"]
    result, failures = [], []
    for mode, v0, case in cases(out):
        a, _, fa = ours(case)
        b, _, fb = liggghts(case)
        rest, trace = trace_differences(a, fa, b, fb)
        clock = {}
        wc = os.path.join(case, "wall-clock.txt")
        if os.path.exists(wc):
            for line in open(wc):
                k, v = line.split()
                clock[k] = float(v)
        ratio = {k: b[k] / a[k] for k in TOLERANCES}
        result.append([mode, v0, a["v_place"], b["v_place"], a["z_place"], b["z_place"], a["W*"], b["W*"],
                       ratio["W*"], a["F_max"], b["F_max"], ratio["F_max"], 1e3 * a["t_peak"], 1e3 * b["t_peak"],
                       ratio["t_peak"], rest, trace, a["wall_dx"], clock.get("wall_clock_ours_s", float("nan")),
                       clock.get("wall_clock_liggghts_s", float("nan"))])
        for k, tol in TOLERANCES.items():
            if abs(ratio[k] - 1) > tol:
                failures.append(f"{mode} v0 = {v0:g} m/s: {k} LIGGGHTS / this code = {ratio[k]:.4f}, beyond 1 +- {tol}")
        if rest > REST_TOLERANCE:
            failures.append(f"{mode} v0 = {v0:g} m/s: F_base at rest differs by up to {rest:.3g} N, "
                            f"beyond {REST_TOLERANCE} N")
        if trace > TRACE_TOLERANCE:
            failures.append(f"{mode} v0 = {v0:g} m/s: F_base over the first {TRACE_STEPS} steps of the impact "
                            f"differs by up to {trace:.3g} F_max, beyond {TRACE_TOLERANCE:g} F_max")
        if a["wall_dx"] > WALL_MAX_DISPLACEMENT:
            failures.append(f"{mode} v0 = {v0:g} m/s: this code's movable wall moved {a['wall_dx']:.3g} m")
        if abs(a["z_place"] - b["z_place"]) > 1e-5:
            failures.append(f"{mode} v0 = {v0:g} m/s: placements differ, z = {a['z_place']} and {b['z_place']} m")
    if not result:
        raise SystemExit(f"error: no runs in {out}")
    with open(os.path.join(out, "validation.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in result:
            w.writerow([r[0]] + [f"{x:.6g}" for x in r[1:]])
    print("| damping | v0 [m/s] | W* ours [N] | W* LIGGGHTS [N] | ratio | F_max ours [N] | F_max LIGGGHTS [N] | ratio "
          "| t_peak ours [ms] | t_peak LIGGGHTS [ms] | ratio | max dF at rest [N] | max dF, impact [F_max] "
          "| wall moved [m] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in result:
        print(f"| {r[0]} | {r[1]:.4g} | {r[6]:.4f} | {r[7]:.4f} | {r[8]:.4f} | {r[9]:.2f} | {r[10]:.2f} | {r[11]:.4f} "
              f"| {r[12]:.3f} | {r[13]:.3f} | {r[14]:.3f} | {r[15]:.2g} | {r[16]:.2g} | {r[17]:.2g} |")
    print("tolerances: " + ", ".join(f"{k} within {100 * t:g} %" for k, t in TOLERANCES.items()) +
          f"; F_base step by step within {REST_TOLERANCE} N at rest and {TRACE_TOLERANCE:g} F_max over the first "
          f"{TRACE_STEPS} steps of the impact; this code's wall within {WALL_MAX_DISPLACEMENT:g} m; placements within "
          "10 um")
    if check:
        for f in failures:
            print("FAIL: " + f)
        if failures:
            sys.exit(1)
        print(f"validation: {len(result)} case(s) within the tolerances")


def plot(out, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cs = cases(out)
    modes = sorted({c[0] for c in cs}, key=lambda m: {"constant": 0, "reduced-mass": 1}.get(m, 9))
    fig, axes = plt.subplots(2, len(modes), figsize=(6.5 * len(modes), 7), squeeze=False, sharex=True,
                             gridspec_kw={"height_ratios": [3, 1.4]})
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]
    for col, mode in enumerate(modes):
        top, bottom = axes[0][col], axes[1][col]
        for n, (m, v0, case) in enumerate([c for c in cs if c[0] == mode]):
            a, ta, fa = ours(case)
            b, tb, fb = liggghts(case)
            xa = [1e3 * (t - a["t_contact"]) for t in ta]
            xb = [1e3 * (t - b["t_contact"]) for t in tb]
            c = colours[n % len(colours)]
            top.plot(xa, fa, color=c, lw=1.6, alpha=0.6, label=f"this code, v0 = {v0:.3g} m/s")
            top.plot(xb, fb, color="k", lw=0.7, ls="--", label="LIGGGHTS" if n == 0 else None)
            # the difference step by step, aligned on each code's contact row
            d = b["contact"] - a["contact"]
            idx = [i for i in range(len(fa)) if 0 <= i + d < len(fb) and -0.5 <= xa[i] <= 4.0]
            bottom.plot([xa[i] for i in idx], [fb[i + d] - fa[i] for i in idx], color=c, lw=0.8)
        top.set_title(f"--damping {mode} (LIGGGHTS: absolute_damping {'on' if mode == 'constant' else 'off'})")
        top.set_xlim(-0.5, 4.0)
        top.grid(alpha=0.3)
        top.legend(fontsize=7)
        bottom.set_xlabel("time after the projectile's first contact [ms]")
        bottom.grid(alpha=0.3)
    axes[0][0].set_ylabel("F_base [N]")
    axes[1][0].set_ylabel("F_base: LIGGGHTS - this code [N]")
    fig.suptitle("F_base(t) every step on data/bed-12568.txt, the same scene in both codes")
    fig.tight_layout()
    fig.savefig(png, dpi=80)


def main(argv):
    if len(argv) < 2 or argv[1].startswith("-"):
        raise SystemExit(__doc__)
    out = argv[1]
    if "--plot" in argv:
        plot(out, argv[argv.index("--plot") + 1])
        return
    table(out, "--check" in argv)


if __name__ == "__main__":
    main(sys.argv)
