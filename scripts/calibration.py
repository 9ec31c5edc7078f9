#!/usr/bin/env python3
"""Tables of the calibration study (docs/calibration.md) from the runs of scripts/calibration.sh.

Usage: python3 scripts/calibration.py OUT [--sweep SPEED_ACCURACY_OUT]
Prints Markdown: the variant table (W*, the side walls' share, packing both ways, the peak as an ensemble over impact
points and beds, peak / W*, wall-clock), the measurement conventions applied to the literal ensemble's force logs, and,
with --sweep, the Eq. 7 fit of F_max(v) of the velocity sweep of scripts/speed-accuracy.sh (alpha on the literal scene).
Writes OUT/calibration.csv. Pure Python (no numpy on the target machine).
"""
import csv
import glob
import json
import math
import os
import re
import statistics
import subprocess
import sys

PAPER_WSTAR, PAPER_PEAK, PAPER_WEIGHT = 5.19, 60.0, 9.87


def load(path):
    with open(path) as f:
        return json.load(f)


def bed_json(out, bed):
    for name in ("prepare.json", "fill.json"):
        p = os.path.join(out, "beds", bed, name)
        if os.path.exists(p):
            return load(p)
    return None


def bed_wall_s(out, bed):
    """Wall-clock of a bed: its fill plus any prepare step (the source bed of a prepare is read from its options)."""
    total = 0.0
    d = os.path.join(out, "beds", bed)
    if os.path.exists(os.path.join(d, "prepare.json")):
        j = load(os.path.join(d, "prepare.json"))
        total += j["wall_s"]
        src = os.path.basename(os.path.dirname(j["input_from"]))
        if not os.path.isdir(os.path.join(out, "beds", src)):
            src = "literal-s1"  # the shipped data/fill.restart is the seed-1 literal fill
        return total, src
    if os.path.exists(os.path.join(d, "fill.json")):
        total += load(os.path.join(d, "fill.json"))["wall_s"]
    return total, None


def impacts(out, bed):
    rows = []
    for d in sorted(glob.glob(os.path.join(out, "impacts", bed + "-p[0-9]"))):
        s = os.path.join(d, "summary.json")
        if os.path.exists(s):
            rows.append((d, load(s)))
    return rows


def command(out, bed):
    d = os.path.join(out, "beds", bed)
    for prog in ("prepare", "fill"):
        ini = os.path.join(d, prog + ".ini")
        if not os.path.exists(ini):
            continue
        opts = {}
        for line in open(ini):
            m = re.match(r"(\S+) = (.*)", line)
            if m:
                opts[m.group(1)] = m.group(2)
        return prog, opts
    return None, {}


def nondefault(prog, opts):
    """The options of a fill/prepare run that differ from their defaults (what makes the variant)."""
    defaults = {"seed": "1", "base-drop": "0", "taps": "0", "wall-friction": "-1", "damping": "constant",
                "radius-distribution": "uniform", "tangential-ratio": "0.2857142857142857", "restitution": "0.9",
                "friction": "0.25", "column-fraction": "0.25", "time-step-factor": "0.02", "rolling-friction": "0"}
    keep = []
    for k, v in opts.items():
        if k in defaults and v != defaults[k]:
            keep.append(f"--{k} {v}")
    return " ".join(keep)


def mean_sd(xs):
    if not xs:
        return float("nan"), float("nan")
    return statistics.mean(xs), (statistics.stdev(xs) if len(xs) > 1 else 0.0)


def force_log(path):
    t, f, fc = [], [], []
    with open(path) as fh:
        for line in fh:
            if line.startswith("#") or not line.strip() or line.lstrip().startswith("time"):
                continue
            c = line.split()
            t.append(float(c[0]))
            f.append(float(c[1]))
            fc.append(float(c[2]))
    return t, f, fc


def sampled_peak(f, n):
    """Mean over sampling phases of the peak of F_base seen every n steps."""
    phases = range(0, n, max(1, n // 10))
    return statistics.mean(max(f[p::n]) for p in phases)


def window_peak(f, w):
    """Peak of the running mean over w steps."""
    s = sum(f[:w])
    best = s
    for i in range(w, len(f)):
        s += f[i] - f[i - w]
        best = max(best, s)
    return best / w


def fit_eq7(points, wstar=None):
    """F = a v^alpha + W*: for each alpha on a grid, linear least squares in (a, W*) (or a alone if W* fixed)."""
    best = None
    for i in range(300, 3000):
        al = i / 1000
        X = [v ** al for v, _ in points]
        Y = [f for _, f in points]
        n = len(X)
        if wstar is None:
            mx, my = sum(X) / n, sum(Y) / n
            a = sum((x - mx) * (y - my) for x, y in zip(X, Y)) / sum((x - mx) ** 2 for x in X)
            w = my - a * mx
        else:
            w = wstar
            a = sum(x * (y - w) for x, y in zip(X, Y)) / sum(x * x for x in X)
        r = sum((y - a * x - w) ** 2 for x, y in zip(X, Y))
        if best is None or r < best[0]:
            best = (r, al, a, w)
    r, al, a, w = best
    return al, a, w, math.sqrt(r / max(1, len(points) - 3))


def plot(out, rows, png=os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "docs",
                                     "calibration.png")):
    """docs/calibration.png: peak against W* for every variant (error bars: sd over points and seeds), the paper's
    point, and the line of the literal ensemble's peak / W* (a pure force-scale change would move along it)."""
    dat = os.path.join(out, "calibration-plot.dat")
    with open(dat, "w") as fh:
        for i, r in enumerate(rows):
            fh.write(f"{r['W'][0]} {r['peak'][0]} {r['peak'][1]} \"{r['variant']}\"\n")
    lit = next((r for r in rows if r["variant"].startswith("literal")), None)
    slope = lit["peak"][0] / lit["W"][0] if lit else 15.6
    script = f"""set terminal pngcairo size 900,600 font ',10'
set output '{png}.tmp'
set title 'Calibration: reference impact (M_w = 3.49 kg, v0 = 10 m/s) on beds of every variant'
set xlabel 'W* at rest [N]'
set ylabel 'F_{{base}}^{{max}} [N] (mean +- sd over impact points and seeds)'
set xrange [4:10.5]
set yrange [0:200]
set key top left
set grid
plot {slope} * x with lines dt 2 lc rgb 'gray' title sprintf('peak / W* of the literal ensemble (%.1f)', {slope}), \\
     '{dat}' using 1:2:3 with yerrorbars pt 7 lc rgb '#1f77b4' title 'variants (docs/calibration.md)', \\
     '' using 1:2:4 with labels offset 0.8,0.6 left font ',8' notitle, \\
     '-' using 1:2 with points pt 3 ps 2.5 lc rgb '#d62728' title 'the paper (W* 5.19 N, peak about 60 N)'
5.19 60
e
"""
    try:
        subprocess.run(["gnuplot"], input=script, text=True, check=True, capture_output=True)
        os.replace(png + ".tmp", png)
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"(no plot: gnuplot failed: {e})", file=sys.stderr)


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit(__doc__)
    out = args[0]
    sweep = args[args.index("--sweep") + 1] if "--sweep" in args else None
    beds = sorted(os.path.basename(d) for d in glob.glob(os.path.join(out, "beds", "*")) if os.path.isdir(d))
    # variants: the literal seeds form one ensemble row, every other bed its own row
    groups = {}
    for b in beds:
        key = "literal" if b.startswith("literal-s") else re.sub(r"-s[2-9]$", " (seeds)", b)
        groups.setdefault(key, []).append(b)
    # a protocol run on seeds 2-5 joins its seed-1 run
    for key in list(groups):
        if key.endswith(" (seeds)"):
            base = key[: -len(" (seeds)")]
            if base in groups:
                groups[key] = groups.pop(base) + groups[key]
    rows = []
    for key, members in groups.items():
        w, side, phib, phic, peaks, ratios, wall, nimp = [], [], [], [], [], [], 0.0, 0
        bedPeaks = []  # each bed's mean peak over its impact points
        cmd = ""
        for b in members:
            j = bed_json(out, b)
            if j is None:
                continue
            imps = impacts(out, b)
            if not imps:
                continue
            ws, src = bed_wall_s(out, b)
            if src:
                ws += bed_wall_s(out, src)[0]
            wall += ws
            side.append(j["side_walls_Fz_N"] / j["weight_N"])
            phib.append(j["phi_bulk"])
            phic.append(j["phi_container"])
            bedPeaks.append(statistics.mean(s["F_max_N"] for _, s in imps))
            for _, s in imps:
                w.append(s["W_star_N"])
                peaks.append(s["F_max_N"])
                ratios.append(s["F_max_N"] / s["W_star_N"])
                wall += s["wall_s"]
                nimp += 1
            if not cmd:
                prog, opts = command(out, b)
                cmd = f"{prog} {nondefault(prog, opts)}".strip()
                if src and not src.startswith("literal-s"):  # a prepare after a non-literal fill: show both
                    fprog, fopts = command(out, src)
                    cmd = f"{fprog} {nondefault(fprog, fopts)}`, then `{cmd}"
        if not peaks:
            continue
        if len(side) > 1 and not key.endswith(")"):
            key += f" ({len(side)} seeds)"
        elif key.endswith(" (seeds)"):
            key = key[: -len(" (seeds)")] + (f" ({len(side)} seeds)" if len(side) > 1 else "")
        rows.append(dict(variant=key, beds=len(side), impacts=nimp, W=mean_sd(w), side=mean_sd(side),
                         phib=mean_sd(phib), phic=mean_sd(phic), peak=mean_sd(peaks), pmin=min(peaks),
                         pmax=max(peaks), ratio=mean_sd(ratios), wall=wall, cmd=cmd,
                         # standard error of the ensemble's mean peak, from the spread of the bed means
                         se=statistics.stdev(bedPeaks) / math.sqrt(len(bedPeaks)) if len(bedPeaks) > 1 else None))
    rows.sort(key=lambda r: (not r["variant"].startswith("literal"), r["variant"]))
    print("| variant | beds x points | W* [N] | side walls carry | phi bulk | phi container | F_base^max [N] mean +- sd "
          "(min-max) | s.e. of the mean over beds [N] | peak / W* | wall-clock [s] | bed made by |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['variant']} | {r['beds']} x {r['impacts'] // max(1, r['beds'])} | {r['W'][0]:.2f} +- {r['W'][1]:.2f} "
              f"| {100 * r['side'][0]:.1f} % | {r['phib'][0]:.4f} | {r['phic'][0]:.4f} | {r['peak'][0]:.1f} +- "
              f"{r['peak'][1]:.1f} ({r['pmin']:.0f}-{r['pmax']:.0f}) | "
              f"{'-' if r['se'] is None else format(r['se'], '.1f')} | {r['ratio'][0]:.1f} | {r['wall']:.0f} | "
              f"`{r['cmd']}` |")
    print(f"\npaper: W* {PAPER_WSTAR} N (Eq. 7 fit; Fig. 6 about 5 N), peak about {PAPER_PEAK} N, peak / W* "
          f"{PAPER_PEAK / PAPER_WSTAR:.1f}, phi 0.557, weight {PAPER_WEIGHT} N\n")
    with open(os.path.join(out, "calibration.csv"), "w", newline="") as fh:
        wr = csv.writer(fh)
        wr.writerow(["variant", "beds", "impacts", "W_star_N", "W_star_sd", "side_share", "phi_bulk", "phi_container",
                     "F_max_N", "F_max_sd", "F_max_min", "F_max_max", "peak_over_W", "wall_s", "command"])
        for r in rows:
            wr.writerow([r["variant"], r["beds"], r["impacts"], r["W"][0], r["W"][1], r["side"][0], r["phib"][0],
                         r["phic"][0], r["peak"][0], r["peak"][1], r["pmin"], r["pmax"], r["ratio"][0], r["wall"],
                         r["cmd"]])
    plot(out, rows)
    # measurement conventions on the literal ensemble
    conv = {}
    for b in groups.get("literal", []):
        for d, s in impacts(out, b):
            t, f, fc = force_log(os.path.join(d, "impact.log"))
            dt = t[1] - t[0]
            tc = round(55e-6 / dt)
            vals = {"every step, signed (the default)": max(f), "every step, tensile contacts left out": max(fc)}
            for n in (100, 500, 1000, 2000):
                vals[f"sampled every {n} steps ({n * dt * 1e3:.2f} ms)"] = sampled_peak(f, n)
            vals[f"running mean over t_c ({tc} steps)"] = window_peak(f, tc)
            vals["running mean over 1 ms"] = window_peak(f, round(1e-3 / dt))
            vals["running mean over 2 ms"] = window_peak(f, round(2e-3 / dt))
            for k, v in vals.items():
                conv.setdefault(k, []).append(v)
    if conv:
        print("| how F_base^max is read (literal ensemble) | mean [N] | sd [N] | / paper's 60 N |")
        print("|---|---|---|---|")
        for k, v in conv.items():
            m, sd = mean_sd(v)
            print(f"| {k} | {m:.1f} | {sd:.1f} | {m / PAPER_PEAK:.2f} |")
        print()
    if sweep:
        pts = []
        for s in glob.glob(os.path.join(sweep, "v0-*", "summary.json")):
            j = load(s)
            pts.append((j["v_impact_mps"], j["F_max_N"], j["W_star_N"]))
        pts.sort()
        if len(pts) >= 4:
            vf = [(v, f) for v, f, _ in pts]
            print("| Eq. 7 fit of the literal velocity sweep (seed 1, centre) | alpha | a [N/(m/s)^alpha] | W* [N] | rms [N] |")
            print("|---|---|---|---|---|")
            for label, p, w in (("all speeds, W* free", vf, None),
                                ("speeds up to 15 m/s (Fig. 9's range), W* free", [x for x in vf if x[0] <= 15], None),
                                ("speeds up to 15 m/s, W* fixed to the bed at rest", [x for x in vf if x[0] <= 15],
                                 pts[0][2])):
                al, a, ww, rms = fit_eq7(p, w)
                print(f"| {label} | {al:.3f} | {a:.3g} | {ww:.2f} | {rms:.2f} |")
            print(f"\npaper: alpha 1.36, a 2.49, W* 5.19 N. This sweep: speeds {pts[0][0]:.2f}-{pts[-1][0]:.2f} m/s\n")


if __name__ == "__main__":
    main()
