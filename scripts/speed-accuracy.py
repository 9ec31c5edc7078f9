#!/usr/bin/env python3
"""Tabulates and plots the runs of scripts/speed-accuracy.sh. Usage: speed-accuracy.py OUT
speed-accuracy.py --fig12 RESULTS_CSV: the largest overlap of each run of a fig12 sweep (drivers/sweep.py fig12), the
runs past 5 % and 10 % of a grain's radius marked, as docs/speed-accuracy.md shows it."""
import csv, json, math, os, subprocess, sys


def fig12_table(path):
    rows = [r for r in csv.DictReader(open(path)) if r["sweep"] == "fig12"]
    key = lambda r: (float(r["projectile_radius_m"]), float(r["v0_mps"]))
    print("| r_p [mm] | v0 [m/s] | impact speed [m/s] | F_max [N] | max overlap / r | past 5 % | past 10 % "
          "| overlap limit |")
    print("|---|---|---|---|---|---|---|---|")
    for r in sorted(rows, key=key):
        lim = ""
        run = os.path.join(os.path.dirname(path), r["dir"], "summary.json")
        if os.path.exists(run):
            lim = "%g" % json.load(open(run)).get("input_overlap-limit", float("nan"))
        if r["status"] != "done":
            print(f"| {float(r['projectile_radius_m']) * 1e3:g} | {float(r['v0_mps']):.4g} | | | {r['status']} | | | |")
            continue
        ov = float(r["max_overlap_ratio"])
        print(f"| {float(r['projectile_radius_m']) * 1e3:g} | {float(r['v0_mps']):.4g} | "
              f"{float(r['v_impact_mps']):.2f} | "
              f"{float(r['F_max_N']):.1f} | {100 * ov:.1f} % | {'yes' if ov > 0.05 else 'no'} | "
              f"{'yes' if ov > 0.10 else 'no'} | {lim} |")
    done = [r for r in rows if r["status"] == "done"]
    for lim in (0.05, 0.10):
        n = sum(float(r["max_overlap_ratio"]) > lim for r in done)
        print(f"\n{n} of {len(done)} runs pass {100 * lim:g} % of a grain's radius", end="")
    print()


if len(sys.argv) == 3 and sys.argv[1] == "--fig12":
    fig12_table(sys.argv[2])
    sys.exit(0)
out = sys.argv[1]
TC = 0.55e-4  # the paper's contact time [s]
runs = {}
for name in sorted(os.listdir(out)):
    f = os.path.join(out, name, "summary.json")
    if os.path.isfile(f):
        runs[name] = json.load(open(f))
ref = runs["verlet-tc200"]["F_max_N"]

def log_rows(path):
    rows = []
    for line in open(path):
        p = line.split()
        if not p or p[0].startswith("#") or p[0] == "time":
            continue
        rows.append((float(p[0]), float(p[1])))
    return rows

table = []
velocity = []
for name, s in runs.items():
    if name.startswith("v0-"):
        velocity.append(s)
        continue
    dt = s["time_step_s"]
    table.append(dict(name=name, dt_over_tc=dt / TC, integrator=s["input_integrator"], stiffness=s["input_stiffness"],
                      wall_s=s["wall_s"], rate=s["particle_steps_per_s"], F_max=s["F_max_N"], W_star=s["W_star_N"],
                      t_peak=s["t_peak_s"], energy_error=s["energy_error"], max_overlap=s["max_overlap_ratio"],
                      rel_error=abs(s["F_max_N"] - ref) / ref, sampling=1))
# F_base sampled every n steps (a coarse .fstat interval), from the paper's setting
base = runs["verlet-tc50"]
rows = log_rows(os.path.join(out, "verlet-tc50", "impact.log"))
t0 = base["t_contact_s"]
for n in (2, 5, 10, 50, 100, 500, 1000):
    fmax = max(F for i, (t, F) in enumerate(rows) if i % n == 0 and t >= t0)
    table.append(dict(name=f"sampling-every-{n}", dt_over_tc=base["time_step_s"] / TC, integrator="verlet",
                      stiffness=base["input_stiffness"], wall_s=base["wall_s"], rate=base["particle_steps_per_s"],
                      F_max=fmax, W_star=base["W_star_N"], t_peak=float("nan"), energy_error=base["energy_error"],
                      max_overlap=base["max_overlap_ratio"], rel_error=abs(fmax - ref) / ref, sampling=n))
cols = ["name", "dt_over_tc", "integrator", "stiffness", "sampling", "wall_s", "rate", "F_max", "W_star", "t_peak",
        "energy_error", "max_overlap", "rel_error"]
with open(os.path.join(out, "speed-accuracy.csv"), "w") as f:
    f.write(",".join(cols) + "\n")
    for r in table:
        f.write(",".join(str(r[c]) for c in cols) + "\n")
failed = os.path.join(out, "failed.txt")
if os.path.isfile(failed):
    print("Runs stopped by the blow-up detection:\n")
    for line in open(failed):
        print("- " + line.strip())
    print()
print("| run | dt / t_c | integrator | k [N/m] | F_base sampled every | wall-clock [s] | F_max [N] | error vs t_c/200 | W* [N] | energy error | max overlap / r |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for r in sorted(table, key=lambda r: (r["name"].split("-")[0], -r["dt_over_tc"], r["sampling"])):
    print(f"| {r['name']} | 1/{1/r['dt_over_tc']:.0f} | {r['integrator']} | {float(r['stiffness']):.3g} | {r['sampling']} | "
          f"{r['wall_s']:.1f} | {r['F_max']:.2f} | {100*r['rel_error']:.2f} % | {r['W_star']:.3f} | "
          f"{100*r['energy_error']:.2f} % | {100*r['max_overlap']:.1f} % |")
# observed order of convergence of F_max in dt, per integrator (least squares of log error against log dt, finest
# excluded since it is the reference)
for integ in ("verlet", "euler", "explicit"):
    pts = [(math.log(r["dt_over_tc"]), math.log(r["rel_error"])) for r in table
           if r["name"].startswith(integ + "-tc") and r["rel_error"] > 1e-6]
    if len(pts) >= 2:
        n = len(pts); mx = sum(p[0] for p in pts) / n; my = sum(p[1] for p in pts) / n
        slope = sum((p[0] - mx) * (p[1] - my) for p in pts) / sum((p[0] - mx) ** 2 for p in pts)
        print(f"\nobserved order of F_max in dt, {integ}: {slope:.2f}")
# where faster impacts leave the linear contact's accurate range (overlap above 5 % of a radius)
if velocity:
    print("\n| v0 [m/s] | impact speed [m/s] | F_max [N] | W* [N] | max overlap / r | energy error |")
    print("|---|---|---|---|---|---|")
    for s in sorted(velocity, key=lambda s: float(s["input_v0"])):
        print(f"| {float(s['input_v0']):g} | {s['v_impact_mps']:.2f} | {s['F_max_N']:.2f} | {s['W_star_N']:.3f} | "
              f"{100*s['max_overlap_ratio']:.1f} % | {100*s['energy_error']:.2f} % |")
    safe = [float(s["input_v0"]) for s in velocity if s["max_overlap_ratio"] <= 0.05]
    print(f"\nlargest v0 with every overlap below 5 % of the radius: {max(safe) if safe else 'none'} m/s")
# plots
def block(name, pts):
    return f"${name} << EOD\n" + "\n".join(" ".join(str(v) for v in p) for p in pts) + "\nEOD\n"
timing = [r for r in table if r["sampling"] == 1 and r["rel_error"] > 1e-6]
pareto, best = [], float("inf")
for r in sorted(timing, key=lambda r: r["wall_s"]):
    if r["rel_error"] < best:
        best = r["rel_error"]; pareto.append(r)
paper = [r for r in timing if r["name"] == "verlet-tc50"]
labelled = [r for r in timing if not r["name"].startswith("euler")]
script = block("all", [(r["rel_error"], r["wall_s"], '"' + r["name"] + '"') for r in labelled])
script += block("euler", [(r["rel_error"], r["wall_s"]) for r in timing if r["name"].startswith("euler")])
script += block("pareto", [(r["rel_error"], r["wall_s"]) for r in sorted(pareto, key=lambda r: r["rel_error"])])
script += block("paper", [(r["rel_error"], r["wall_s"]) for r in paper])
script += """set terminal pngcairo size 900,600
set output 'docs/speed-accuracy.png'
set logscale xy
set format x '10^{%L}'
set xlabel 'relative error of F_{base}^{max} against velocity Verlet at t_c/200'
set ylabel 'wall-clock time of the impact [s]'
set title 'Speed against accuracy, reference impact (M_w = 3.49 kg, v0 = 10 m/s)'
set key top right
plot $all u 1:2 w p pt 7 ps 1.2 t 'runs', $all u 1:2:3 w labels offset 1,0.6 font ',8' notitle, \\
     $euler u 1:2 w p pt 4 ps 1.6 t 'symplectic Euler (same positions as Verlet)', \\
     $pareto u 1:2 w l lw 2 t 'Pareto front', $paper u 1:2 w p pt 6 ps 3 lw 2 t "the paper's choice (Verlet, t_c/50)"
"""
subprocess.run(["gnuplot"], input=script.encode(), check=True)
conv = ""
for integ in ("verlet", "euler", "explicit"):
    pts = sorted((r["dt_over_tc"], r["rel_error"]) for r in table if r["name"].startswith(integ + "-tc") and r["rel_error"] > 1e-6)
    conv += block(integ, pts)
conv += """set terminal pngcairo size 800,560
set output 'docs/convergence.png'
set logscale xy
set format y '10^{%L}'
set xlabel 'dt / t_c (t_c = 55 us)'
set ylabel 'relative error of F_{base}^{max}'
set title 'Convergence of the peak force with the time step'
set key top left
plot $verlet w lp pt 7 lw 2 t 'velocity Verlet', $euler w lp pt 5 lw 2 t 'symplectic Euler', \\
     $explicit w lp pt 9 lw 2 t 'explicit Euler (the runs that did not blow up)', \\
     0.05*(x/0.02) w l dt 2 t 'order 1', 0.05*(x/0.02)**2 w l dt 3 t 'order 2'
"""
subprocess.run(["gnuplot"], input=conv.encode(), check=True)
