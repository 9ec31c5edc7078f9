#!/usr/bin/env python3
"""Sweeps of the paper reproduction: independent runs of the drivers, resumable, a results table.

  drivers/sweep.py SWEEP [SWEEP ...] --out DIR [--jobs 2] [--bin build] [--from data/fill.restart | --fill-seed N]
  drivers/sweep.py table1 --out sweep --dry-run               # list the runs
  drivers/sweep.py table1 fig9 --out sweep --slurm submit.sh [--partition P --account A --mem 2G --time-limit T
                   --cpus-per-task N --preamble modules.sh]  # Slurm job arrays instead of running here: bash submit.sh

Sweeps (paper Sec. III-IV):
  table1   release once per Table I wall mass (data/table1-masses.csv, 27 masses) from the fill, then the impact for
           each v0 = 10/sqrt(8), 10/sqrt(4), 10/sqrt(2), 10 m/s from that released bed (108 impacts; Figs. 7, 8, 10, 13)
  fig9     M_w = 3.4914 kg, impact speeds from 0.25 to 15 m/s (12 impacts; Fig. 9); speeds below the free fall from
           h0 = 0.2 m start the projectile lower (h0 = bed height + v^2 / 2g with v0 = 0)
  fig11    the same speeds with grains ten times stiffer (k = 1.2e6 N/m, t_c and the time step from the new stiffness):
           its own fill and release first (Fig. 11)
  fig12    projectile radius 5, 10, 20, 40 mm at the four v0 (16 impacts; Fig. 12); the impacts' overlap guard is
           --fig12-overlap-limit (the 20 and 40 mm projectiles press grains beyond impact's default 50 % of a
           radius with a stable time step: the linear contact is then past its valid range, docs/speed-accuracy.md)
  ensemble F_max against M_w with the bed's scatter (paper Figs. 7-8): 8 masses (the heaviest and lightest of Table I
           and those around where the walls start to slide), 3 fills (--seeds; seed 1 is the shipped bed), each
           released and hit at 3 points (the centre and 5 mm, a mean grain diameter, either side of it along y, at
           the same distance from the movable wall) at v0 = 10 and 5 m/s (144 impacts; docs/ensemble.md)
  reduced  a few masses at one velocity (3.4914 and 1.0474 kg, v0 = 10 m/s): the pipeline end to end, for the tests
The releases run at the bed's own time step (t_c/50; --release-time-step-factor) to 1e-5 M g d
(--release-tolerance). --wall-static-ratio S releases every wall with a static base friction S times the kinetic one
(the default 1 is the scene's reading; docs/release.md), and --eta E with mu* = E M_w instead of the paper's 0.21
1/kg (a test of how the releases scale, not the paper's scene); use one --out per choice. The table1 impacts stop 3 ms after the peak once the movable wall has been at rest 1 ms
(--table1-after-peak; their dx_max is then complete), the others --after-peak after it (docs/study-budget.md).
Runs start longest first where their order is free; each of the --jobs runs at once gets an equal share of the
cores (--threads).
Every run is a separate process of build/fill, build/release or build/impact with its output in its own directory;
a run whose result file exists is skipped, so a killed sweep continues where it stopped. DIR/results.csv holds one
row per impact (all parameters and outputs), rewritten (atomically) after every run. Progress: one line per finished
run and, every 30 s, the latest progress line of each running one.
"""
import argparse
import csv
import json
import math
import os
import re
import shlex
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
V0S = [10 / math.sqrt(8), 10 / math.sqrt(4), 10 / math.sqrt(2), 10.0]
REFERENCE_MASS = 3.4914
SPEEDS = [0.25, 0.5, 1, 1.5, 2, 3, 4, 5, 7, 10, 12.5, 15]  # impact speeds of Figs. 9 and 11 [m/s]
BED_TOP = 0.0954  # height of the projectile's centre at first contact on the shipped bed [m] (summary.json z_place - gap)
H0, G = 0.2, 9.8
STIFF_K = 1.2e6
STIFF_TC = 55e-6 * math.sqrt(1.2e5 / STIFF_K)
ETA = 0.21  # the paper's mu* = eta M_w [1/kg] (Sec. II C)
ENSEMBLE_MASSES = [3.4914, 2.0948, 1.3966, 1.0474, 0.931, 0.8146, 0.4655, 0.2606]  # from Table I [kg]
ENSEMBLE_V0S = [10.0, 5.0]
ENSEMBLE_OFFSETS_Y = [0.0, -0.005, 0.005]  # impact points: y offsets from the centre [m]
FIG12_OVERLAP_LIMIT = 2.0  # fig12 impacts: --overlap-limit, above their largest overlap / radius (1.83)
SHIPPED_BED = os.path.join(REPO, "data", "fill.restart")  # build/fill --seed 1, bit for bit (ctest -L long)
COLUMNS = ["sweep", "run", "status", "fill_seed", "offset_y_m", "wall_mass_kg", "wall_eta_per_kg", "wall_static_ratio", "v0_mps", "h0_m", "projectile_radius_m", "stiffness_Npm",
           "v_impact_mps", "W_star_N", "F_max_N", "t_peak_s", "t_contact_s", "dx_max_m", "dx_release_m",
           "max_overlap_ratio", "energy_error", "time_step_s", "wall_s", "threads", "dir"]


class Task:
    """One process: kind fill, release or impact; `result` is the file whose existence means done."""

    def __init__(self, name, kind, outdir, args, deps=(), meta=None):
        self.name, self.kind, self.outdir, self.args, self.deps = name, kind, outdir, args, list(deps)
        self.meta = meta or {}
        self.result = os.path.join(outdir, {"fill": "fill.json", "release": "release.json", "impact": "summary.json"}[kind])
        self.proc, self.start, self.status = None, 0.0, None

    def done(self):
        if not os.path.exists(self.result):
            return False
        if self.kind == "impact":
            return True
        j = json.load(open(self.result))
        return bool(j.get("settled", j.get("at_rest", False)))

    def command(self, binary, threads=1):
        cmd = [os.path.join(binary, self.kind)] + self.args + ["--out", self.outdir, "--threads", str(threads)]
        if self.kind in ("fill", "release") and os.path.exists(os.path.join(self.outdir, self.kind + ".restart")):
            cmd.append("--resume")  # a killed fill or release continues from its last checkpoint
        return cmd


def available_cores():
    """The cores this process may use, as the programs count them: OMP_NUM_THREADS when set, else its CPU affinity."""
    try:
        n = int(os.environ.get("OMP_NUM_THREADS", "").split(",")[0])
    except ValueError:
        n = 0
    return n if n >= 1 else len(os.sched_getaffinity(0))


def threads_per_job(jobs):
    """Each of `jobs` runs at once gets an equal share of the cores (at least one), so that they do not oversubscribe."""
    return max(1, available_cores() // jobs)


def speed_setup(v):
    """v0 and h0 that give impact speed v on the shipped bed (free fall from h0)."""
    fall = 2 * G * (H0 - BED_TOP)
    if v * v >= fall:
        return math.sqrt(v * v - fall), H0
    return 0.0, BED_TOP + v * v / (2 * G)


def table1_masses():
    rows = [r for r in open(os.path.join(REPO, "data", "table1-masses.csv")) if r.strip() and not r.startswith("#")]
    return [float(r.split(",")[0]) for r in rows[1:]]


def build_tasks(sweeps, out, bed, after_peak, masses=None, v0s=None, table1_after_peak=0.003,
                release_tolerance=1e-5, release_time_step_factor=0, fill_seed=None, seeds=(1, 2, 3),
                fig12_overlap_limit=FIG12_OVERLAP_LIMIT, static_ratio=1.0, eta=ETA):
    tasks, by_name = [], {}

    def add(t):
        if t.name not in by_name:
            by_name[t.name] = t
            tasks.append(t)
        return by_name[t.name]

    def seed_fill(seed):
        return add(Task(f"fill-seed{seed}", "fill", os.path.join(out, "fills", f"seed{seed}"), ["--seed", str(seed)]))

    bed_fill = None
    if fill_seed is not None:  # the sweep's own bed instead of --from (seed 1 is the shipped data/fill.restart)
        bed_fill = seed_fill(fill_seed)
        bed = os.path.join(bed_fill.outdir, "fill.restart")

    def release(mass, source=bed, tag="", fill=None):
        args = ["--from", source, "--wall-mass", f"{mass:g}", "--t-max", "10", "--settle-tolerance",
                f"{release_tolerance:g}"]
        if release_time_step_factor:  # 0: the bed's own time step
            args += ["--time-step-factor", f"{release_time_step_factor:g}"]
        if static_ratio != 1:  # the impacts keep the ratio and eta their released bed has
            args += ["--wall-static-ratio", f"{static_ratio:.10g}"]
        if eta != ETA:
            args += ["--eta", f"{eta:.10g}"]
        fill = fill or (bed_fill if source == bed else None)
        return add(Task(f"release{tag}-{mass:g}", "release", os.path.join(out, "releases", f"{tag or 'bed'}-{mass:g}"),
                        args, [fill.name] if fill else []))

    def impact(sweep, name, rel, v0, h0=H0, rp=0.005, k=None, after=after_peak, wall_rest=False, offset_y=0.0,
               seed=None, overlap_limit=None):
        args = ["--from", os.path.join(rel.outdir, "release.restart"), "--v0", f"{v0:.10g}", "--h0", f"{h0:.10g}",
                "--projectile-radius", f"{rp:g}", "--after-peak", f"{after:g}", "--no-restart"]  # 15 MB each
        if wall_rest:  # on until the wall stops: its largest displacement (docs/study-budget.md)
            args += ["--until-wall-rest"]
        if k:
            args += ["--stiffness", f"{k:g}"]
        if offset_y:
            args += ["--offset-y", f"{offset_y:g}"]
        if overlap_limit is not None:  # impact's blow-up guard on the largest overlap / radius (its default 0.5)
            args += ["--overlap-limit", f"{overlap_limit:g}"]
        meta = dict(sweep=sweep, run=name, wall_mass_kg=rel.args[3], v0_mps=v0, h0_m=h0, projectile_radius_m=rp,
                    stiffness_Npm=k or 1.2e5, offset_y_m=offset_y, wall_eta_per_kg=eta,
                    fill_seed=seed if seed is not None else (fill_seed if fill_seed is not None else ""))
        return add(Task(f"{sweep}/{name}", "impact", os.path.join(out, sweep, name), args, [rel.name], meta))

    for sweep in sweeps:
        if sweep in ("table1", "reduced"):
            ms = masses or (table1_masses() if sweep == "table1" else [REFERENCE_MASS, 1.0474])
            vs = v0s or (V0S if sweep == "table1" else [10.0])
            for m in ms:
                rel = release(m)
                for v0 in vs:
                    if sweep != "table1":
                        impact(sweep, f"M{m:g}-v{v0:.4g}", rel, v0)
                    elif m == REFERENCE_MASS and v0 == 10.0:  # frames for the Fig. 4 snapshots (about 60 MB), after too
                        t = impact(sweep, f"M{m:g}-v{v0:.4g}", rel, v0, wall_rest=True)
                        t.args += ["--data-every", "1500"]
                    else:
                        impact(sweep, f"M{m:g}-v{v0:.4g}", rel, v0, after=table1_after_peak, wall_rest=True)
        elif sweep == "fig9":
            rel = release(REFERENCE_MASS)
            for v in SPEEDS:
                v0, h0 = speed_setup(v)
                impact(sweep, f"v{v:g}", rel, v0, h0)
        elif sweep == "fig11":
            fill = add(Task("fill-stiff", "fill", os.path.join(out, "fills", "stiff"),
                            ["--seed", "1", "--stiffness", f"{STIFF_K:g}", "--collision-time", f"{STIFF_TC:.10g}"]))
            rel = release(REFERENCE_MASS, os.path.join(fill.outdir, "fill.restart"), "stiff")
            rel.deps.append(fill.name)
            for v in SPEEDS:
                v0, h0 = speed_setup(v)
                impact(sweep, f"v{v:g}", rel, v0, h0, k=STIFF_K)
        elif sweep == "ensemble":
            for seed in seeds:
                if seed == 1 and bed == SHIPPED_BED and fill_seed is None:
                    source, fill = bed, None  # the shipped bed is fill --seed 1
                else:
                    fill = seed_fill(seed)
                    source = os.path.join(fill.outdir, "fill.restart")
                for m in masses or ENSEMBLE_MASSES:
                    rel = release(m, source, f"seed{seed}", fill)
                    for v0 in v0s or ENSEMBLE_V0S:
                        for dy in ENSEMBLE_OFFSETS_Y:
                            impact(sweep, f"seed{seed}/M{m:g}-v{v0:.4g}-y{dy * 1e3:+g}mm", rel, v0,
                                   after=table1_after_peak, offset_y=dy, seed=seed)
        elif sweep == "fig12":
            rel = release(REFERENCE_MASS)
            for rp in (0.005, 0.01, 0.02, 0.04):
                for v0 in V0S:
                    impact(sweep, f"r{rp * 1e3:g}mm-v{v0:.4g}", rel, v0, rp=rp, overlap_limit=fig12_overlap_limit)
        else:
            raise UsageError(f"unknown sweep '{sweep}' (table1, fig9, fig11, fig12, ensemble, reduced)")
    return tasks


def write_results(out, tasks):
    rows = []
    for t in tasks:
        if t.kind != "impact":
            continue
        row = {c: "" for c in COLUMNS}
        row.update({k: v for k, v in t.meta.items() if k in row})
        row["dir"] = os.path.relpath(t.outdir, out)
        if t.done():
            s = json.load(open(t.result))
            row["status"] = "done"
            for c in ("v_impact_mps", "W_star_N", "F_max_N", "t_peak_s", "t_contact_s", "dx_max_m", "max_overlap_ratio",
                      "energy_error", "time_step_s", "wall_s"):
                row[c] = s.get(c, "")
            row["threads"] = s.get("input_threads", 1)
            rel = os.path.join(os.path.dirname(t.args[1]), "release.json")
            if os.path.exists(rel):  # the wall's displacement during the release (the paper's Eq. 10 width)
                row["dx_release_m"] = json.load(open(rel)).get("dx_final_m", "")
            row["wall_mass_kg"] = s.get("wall_mass_kg", row["wall_mass_kg"])
            row["wall_static_ratio"] = s.get("wall_static_ratio", 1.0)  # absent from a summary: the scene's 1
        elif t.status == "failed":
            row["status"] = "failed"
        else:
            continue
        rows.append(row)
    tmp = os.path.join(out, "results.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, COLUMNS)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, os.path.join(out, "results.csv"))
    return rows


def last_progress(path):
    try:
        with open(path, "rb") as f:
            f.seek(max(0, os.path.getsize(path) - 400))
            lines = [l for l in f.read().decode(errors="replace").splitlines() if l.startswith("t = ")]
        return lines[-1] if lines else ""
    except OSError:
        return ""


class SweepRecord:
    """DIR/sweep.json: the wall-clock of each invocation of the sweep (start, end, jobs, threads per run, runs done
    in it), rewritten atomically after every run; the report's budget adds them up (a resumed sweep has several)."""

    def __init__(self, out, jobs, threads):
        self.path = os.path.join(out, "sweep.json")
        try:
            self.invocations = json.load(open(self.path)).get("invocations", [])
        except (OSError, ValueError):
            self.invocations = []
        self.me = {"start": time.time(), "end": time.time(), "jobs": jobs, "threads": threads, "runs": 0}
        self.invocations.append(self.me)

    def update(self, runs):
        self.me["end"], self.me["runs"] = time.time(), runs
        with open(self.path + ".tmp", "w") as f:
            json.dump({"invocations": self.invocations}, f, indent=1)
        os.replace(self.path + ".tmp", self.path)


def impact_steps(t):
    """A lower bound of an impact's time steps before any impact has finished: the 5 ms rest window, the peak (1.5 ms
    after contact at v >= 3 m/s, 15 ms below), --after-peak, 1 ms at rest with --until-wall-rest; dt = t_c/50."""
    a = t.args
    after = float(a[a.index("--after-peak") + 1])
    v0, h0 = float(a[a.index("--v0") + 1]), float(a[a.index("--h0") + 1])
    v = math.sqrt(v0 * v0 + 2 * G * max(0.0, h0 - BED_TOP))
    dt = 0.02 * 55e-6 * math.sqrt(1.2e5 / t.meta.get("stiffness_Npm", 1.2e5))
    return (0.005 + (0.0015 if v >= 3 else 0.015) + after + (0.001 if "--until-wall-rest" in a else 0)) / dt


def eta_seconds(pending, running, durations, jobs, now, step_rate=None):
    """The time left: each pending run costs the mean of the finished runs of its kind and sweep (else of its kind;
    an impact before any has finished, impact_steps at the step rate measured so far, step_rate [steps/s]; else the
    mean of all), each running one that cost less its time so far; the sum shared by the jobs."""
    def cost(t):
        for key in ((t.kind, t.meta.get("sweep")), (t.kind, None)):
            d = durations.get(key)
            if d:
                return sum(d) / len(d)
        if t.kind == "impact" and step_rate:
            return impact_steps(t) / step_rate
        d = durations.get((None, None))
        return sum(d) / len(d) if d else 0.0
    left = sum(cost(t) for t in pending) + sum(max(0.0, cost(t) - (now - t.start)) for t in running)
    return left / max(1, jobs)


def priority(t):
    """Longest first, where the order is free: the fills (every release waits on them), the releases from the lightest
    wall on (a lighter wall slides longer), then the impacts, the stiff grains' first (their time step is a third)."""
    if t.kind == "fill":
        return (0, 0.0)
    if t.kind == "release":
        return (1, float(t.args[3]))
    return (2, 0.0 if t.meta.get("stiffness_Npm", 1.2e5) > 1.2e5 else 1.0)


def run(tasks, out, binary, jobs):
    pending = sorted((t for t in tasks if not t.done()), key=priority)
    total, skipped = len(tasks), len(tasks) - len(pending)
    threads = threads_per_job(jobs)
    print(f"sweep: {total} runs, {skipped} already done, {len(pending)} to run with {jobs} at once, {threads} "
          f"thread{'s' if threads > 1 else ''} each", flush=True)
    by_name = {t.name: t for t in tasks}
    running, finished, failed, t0, last_status = [], 0, 0, time.time(), time.time()
    durations = {}  # (kind, sweep), (kind, None), (None, None): the finished runs' wall-clock times
    rates, grains = [], None  # the finished runs' particle-steps/s; the bed's grains (a fill's or release's record)
    record = SweepRecord(out, jobs, threads)
    record.update(0)
    while pending or running:
        for t in list(pending):
            if len(running) >= jobs:
                break
            deps = [by_name[d] for d in t.deps]
            if any(d.status == "failed" for d in deps):
                t.status = "failed"
                pending.remove(t)
                failed += 1
                print(f"  skip {t.name}: a run it needs failed", flush=True)
                continue
            if all(d.done() for d in deps):
                os.makedirs(os.path.dirname(t.outdir) or ".", exist_ok=True)
                log = open(t.outdir + ".log", "w")
                t.proc = subprocess.Popen(t.command(binary, threads), stdout=log, stderr=subprocess.STDOUT)
                t.start = time.time()
                running.append(t)
                pending.remove(t)
        time.sleep(0.5)
        for t in list(running):
            if t.proc.poll() is None:
                continue
            running.remove(t)
            dt = time.time() - t.start
            ok = t.proc.returncode == 0 and t.done()
            t.status = "done" if ok else "failed"
            finished += 1
            failed += not ok
            if ok:
                for key in ((t.kind, t.meta.get("sweep")), (t.kind, None), (None, None)):
                    durations.setdefault(key, []).append(dt)
                s = json.load(open(t.result))  # the run's summary: its speed, and an impact's results
                if isinstance(s.get("particle_steps_per_s"), (int, float)):
                    rates.append(s["particle_steps_per_s"])
                grains = s.get("N", grains) if t.kind != "impact" else grains
            detail = ""
            if ok and t.kind == "impact":
                detail = f": F_max = {s['F_max_N']:.2f} N, W* = {s['W_star_N']:.3f} N, v = {s['v_impact_mps']:.3f} m/s"
            elif not ok:
                tail = open(t.outdir + ".log").read().strip().splitlines()[-1:] or [""]
                detail = f": FAILED (exit {t.proc.returncode}): {tail[0]}"
            step_rate = sum(rates) / len(rates) / grains if rates and grains else None
            eta = eta_seconds(pending, running, durations, jobs, time.time(), step_rate)
            record.update(finished)
            print(f"[{finished + skipped}/{total} done, {len(running)} running, {failed} failed, ETA {eta / 60:.0f} min] "
                  f"{t.name} in {dt:.0f} s{detail}", flush=True)
            write_results(out, tasks)
        if running and time.time() - last_status > 30:
            last_status = time.time()
            for t in running:
                print(f"    {t.name} ({time.time() - t.start:.0f} s): {last_progress(t.outdir + '.log')}", flush=True)
    rows = write_results(out, tasks)
    record.update(finished)
    print(f"sweep: done in {time.time() - t0:.0f} s; {len(rows)} impacts in {os.path.join(out, 'results.csv')}; "
          f"{failed} failed", flush=True)
    return failed


STAGES = ("fill", "release", "impact")
STAGE_TIME = {"fill": "06:00:00", "release": "01:00:00", "impact": "01:00:00", "collect": "00:10:00"}
SLURM_TIME = re.compile(r"^(\d+-)?\d+(:\d+){0,2}$")  # Slurm's forms: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S
SLURM_MEM = re.compile(r"^\d+[KMGT]?$")
SLURM_NAME = re.compile(r"^[A-Za-z0-9_.,+-]+$")  # partition (or a comma-separated list of them), account


class UsageError(Exception):
    """Bad input: main prints it as one line 'error: ...' and exits with status 2."""


def time_limits(spec):
    """--time-limit: 'T' for every stage, or 'STAGE=T,...' (fill, release, impact, collect); the others keep theirs."""
    limits = dict(STAGE_TIME)
    for item in (spec.split(",") if spec else []):
        stage, _, value = item.rpartition("=")
        for st in ([stage] if stage else STAGES):
            if st not in limits:
                raise UsageError(f"--time-limit: unknown stage '{st}' (fill, release, impact, collect)")
            if not SLURM_TIME.match(value):
                raise UsageError(f"--time-limit: '{value}' is not a Slurm time (MM, HH:MM:SS, D-HH:MM:SS)")
            limits[st] = value
    return limits


def sbatch_value(what, value):
    """A value for an #SBATCH line: Slurm reads single quotes there but no shell escapes, so a quote or a line break
    in it cannot be written."""
    if "'" in value or "\n" in value:
        raise UsageError(f"{what} '{value}' has a quote or a line break, which an #SBATCH line cannot hold")
    return shlex.quote(value)


def write_file(path, text, mode=0o644):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.chmod(path + ".tmp", mode)
    os.replace(path + ".tmp", path)


def write_slurm(path, tasks, argv, out, opts):
    """The Slurm scripts: OUT/slurm/STAGE.sbatch, one per stage (fill, release, impact; collect writes results.csv),
    each task of its job array one run of this sweep (--run-task STAGE:INDEX), logs in OUT/logs/%x-%A_%a.out; and
    `path`, a script that submits them in order with the dependencies."""
    sdir, logs = os.path.join(out, "slurm"), os.path.join(out, "logs")
    os.makedirs(sdir, exist_ok=True)
    os.makedirs(logs, exist_ok=True)
    me, q = os.path.abspath(__file__), shlex.quote
    limits, preamble = time_limits(opts.time_limit), opts.preamble_lines
    sweep_cmd = " ".join(q(x) for x in ["python3", me] + argv)
    scripts = {}
    for stage in STAGES + ("collect",):
        idx = [i for i, t in enumerate(tasks) if t.kind == stage] if stage != "collect" else [0]
        if not idx:
            continue
        log = "%x-%A_%a.out" if stage != "collect" else "%x-%j.out"
        what = "writes results.csv from the runs on disk"
        head = ["#!/bin/bash",
                f"# Slurm {stage} stage of: drivers/sweep.py {' '.join(q(x) for x in argv)}",
                f"# submitted by {os.path.basename(path)}; " + (what if stage == "collect" else
                                                               "each array task is one run, a finished one exits at once"),
                f"#SBATCH --job-name=dpm-{stage}",
                f"#SBATCH --output={sbatch_value('--out', os.path.join(logs, log))}",
                f"#SBATCH --chdir={sbatch_value('--out', out)}",
                f"#SBATCH --cpus-per-task={opts.cpus_per_task if stage != 'collect' else 1}",
                f"#SBATCH --time={limits[stage]}"]
        head += [f"#SBATCH --partition={opts.partition}"] if opts.partition else []
        head += [f"#SBATCH --account={opts.account}"] if opts.account else []
        head += [f"#SBATCH --mem={opts.mem}"] if opts.mem else []
        head += ["# --preamble " + os.path.basename(opts.preamble) + ":"] + preamble if preamble else []
        if stage == "collect":
            body = [f"exec {sweep_cmd} --collect"]
        else:
            body = ['export OMP_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"  # the run takes the cores Slurm gave it',
                    f'exec {sweep_cmd} --run-task {stage}:"$SLURM_ARRAY_TASK_ID"']
        scripts[stage] = os.path.join(sdir, stage + ".sbatch")
        write_file(scripts[stage], "\n".join(head + body) + "\n", 0o755)

    # Dependencies: Slurm's belong to a whole job array, not to one of its tasks, so one impact array would wait for
    # every release (and one failed release would block every impact). So a stage's runs are submitted in one array per
    # set of runs they need: the impacts of one release form an array that waits only for that release's array task
    # (afterok:<jobid>_<task>), and starts as soon as it ends; the releases from the same fill (or from --from) form one.
    # --kill-on-invalid-dep cancels the runs of a failed one instead of leaving them pending for ever.
    # (aftercorr would pair task i with task i, which needs one impact per release.)
    by_name = {t.name: (t.kind, i) for kind in STAGES for i, t in enumerate(x for x in tasks if x.kind == kind)}
    lines = ["#!/bin/bash", f"# Submits the Slurm stages of: drivers/sweep.py {' '.join(q(x) for x in argv)}",
             "# (job arrays: one task per run; resubmitting skips the finished runs; logs in OUT/logs)",
             "set -euo pipefail", f"mkdir -p {q(logs)}",
             "submit() { local id; id=$(sbatch --parsable \"$@\") || exit 1; echo \"${id%%;*}\"; }"]
    jobvar, ends, n = {}, [], 0
    for stage in STAGES:
        groups = {}
        for t in tasks:
            if t.kind == stage:
                groups.setdefault(tuple(t.deps), []).append(by_name[t.name][1])
        for deps, idx in groups.items():
            var = f"{stage}{n}"
            n += 1
            dep = ",".join(f"afterok:${{{jobvar[by_name[d][0]][by_name[d][1]]}}}_{by_name[d][1]}" for d in deps)
            dep = f" --dependency={dep} --kill-on-invalid-dep=yes" if deps else ""
            lines.append(f"{var}=$(submit --array={array_spec(idx)}{dep} {q(scripts[stage])})")
            lines.append(f'echo "{stage} runs {array_spec(idx)}: job array ${var}"')
            for i in idx:
                jobvar.setdefault(stage, {})[i] = var
            if stage == "impact":
                ends.append(var)
    lines.append(f"collect=$(submit --dependency=afterany:{':'.join('$' + v for v in ends)} {q(scripts['collect'])})"
                 if ends else f"collect=$(submit {q(scripts['collect'])})")
    lines.append(f'echo "results.csv: job $collect writes {q(os.path.join(out, "results.csv"))} once every impact '
                 'has ended"')
    write_file(path, "\n".join(lines) + "\n", 0o755)


def array_spec(idx):
    """Slurm's --array list of indices: runs of consecutive ones as ranges (0-3,8,10-11)."""
    parts, i = [], 0
    while i < len(idx):
        j = i
        while j + 1 < len(idx) and idx[j + 1] == idx[j] + 1:
            j += 1
        parts.append(f"{idx[i]}-{idx[j]}" if j > i else f"{idx[i]}")
        i = j + 1
    return ",".join(parts)


class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(message)


def run_task(spec, tasks, binary):
    """--run-task KIND:INDEX: run that one run here (a Slurm array task), unless it is done; its status."""
    kind, _, idx = spec.partition(":")
    runs = [t for t in tasks if t.kind == kind]
    if kind not in STAGES or not idx.isdigit():
        raise UsageError(f"--run-task '{spec}' is not KIND:INDEX (KIND fill, release or impact; INDEX from 0)")
    if int(idx) >= len(runs):
        raise UsageError(f"--run-task '{spec}': this sweep has {len(runs)} {kind} run{'s' * (len(runs) != 1)}"
                         + (f" (INDEX 0 to {len(runs) - 1})" if runs else ""))
    t = runs[int(idx)]
    if t.done():
        print(f"{t.name}: done already")
        return 0
    by_name = {x.name: x for x in tasks}
    missing = [d for d in t.deps if not by_name[d].done()]
    if missing:
        print(f"error: {t.name} needs {', '.join(missing)}, not done", file=sys.stderr)
        return 1
    os.makedirs(os.path.dirname(t.outdir) or ".", exist_ok=True)
    cmd = t.command(binary, available_cores())  # the cores the scheduler gave this task
    print(f"{t.name}: " + " ".join(shlex.quote(c) for c in cmd), flush=True)
    try:
        return subprocess.call(cmd)
    except OSError as e:
        print(f"error: cannot run {cmd[0]}: {e.strerror}", file=sys.stderr)
        return 2


def main():
    ap = Parser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweeps", nargs="+")
    ap.add_argument("--out", required=True)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--bin", default=os.path.join(REPO, "build"))
    ap.add_argument("--from", dest="bed", default=SHIPPED_BED, help="settled bed (a fill's restart)")
    ap.add_argument("--after-peak", type=float, default=0.02, help="impact run time after the peak [s] (fig9, fig11, "
                    "fig12, reduced: at 0.25 m/s the peak comes 14 ms after contact)")
    ap.add_argument("--table1-after-peak", type=float, default=0.003,
                    help="table1's impacts (v0 >= 3.5 m/s: the peak within 1.3 ms of contact) run this long after the "
                    "peak, and on until the wall has been at rest 1 ms [s]")
    ap.add_argument("--release-tolerance", type=float, default=1e-5,
                    help="a release ends once the wall rests and the grains' kinetic energy is below this x M g d "
                    "(release's default is 1e-7; 1e-5 moves W* and F_max by at most 0.1 %% and 0.25 %%, far inside "
                    "the bed-to-bed spread: docs/speed-accuracy.md)")
    ap.add_argument("--release-time-step-factor", type=float, default=0,
                    help="the releases' time step dt = factor x t_c (0, the default: the bed's own, the fill's t_c/50; "
                    "the impacts keep t_c/50 whatever the release used). 0.1 is five times cheaper but raises the mean "
                    "F_max of the walls that slide by 13 %% at 10 m/s: docs/speed-accuracy.md")
    ap.add_argument("--fig12-overlap-limit", type=float, default=FIG12_OVERLAP_LIMIT,
                    help="fig12's impacts stop (a blow-up) when an overlap exceeds this fraction of a grain's radius "
                    "(build/impact --overlap-limit, its default 0.5; > 0). The 20 and 40 mm projectiles at 7.07 and "
                    "10 m/s pass 0.5 with a stable time step, the linear contact far beyond its valid range: "
                    "docs/speed-accuracy.md lists each run's largest overlap")
    ap.add_argument("--wall-static-ratio", type=float, default=1.0,
                    help="static/kinetic base friction of every released wall, >= 1 (1: the scene's; docs/release.md)")
    ap.add_argument("--eta", type=float, default=ETA,
                    help="base friction mu* = eta M_w of every released wall [1/kg] (0.21: the paper's)")
    ap.add_argument("--fill-seed", type=int, help="make the bed with build/fill --seed N first, instead of --from "
                    "(seed 1 gives the shipped data/fill.restart, bit for bit)")
    ap.add_argument("--seeds", default="1,2,3", help="ensemble: the fills' seeds (1: the shipped bed, unless --from)")
    ap.add_argument("--masses", help="comma-separated wall masses instead of the sweep's")
    ap.add_argument("--v0", help="comma-separated v0 instead of the sweep's")
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--dry-run", action="store_true")
    mode.add_argument("--slurm", metavar="FILE", help="write the Slurm scripts (OUT/slurm/STAGE.sbatch) and FILE, "
                      "which submits them with their dependencies (docs/reproduction.md)")
    mode.add_argument("--run-task", metavar="KIND:INDEX", help="run one task (what a Slurm array task does)")
    mode.add_argument("--collect", action="store_true", help="only write results.csv from the runs on disk")
    sl = ap.add_argument_group("Slurm (with --slurm)")
    sl.add_argument("--partition", help="#SBATCH --partition")
    sl.add_argument("--account", help="#SBATCH --account")
    sl.add_argument("--mem", help="#SBATCH --mem, memory per run (e.g. 2G; an impact needs about 0.5 G)")
    sl.add_argument("--time-limit", metavar="T|STAGE=T,...",
                    help="#SBATCH --time, for every stage or per stage (defaults: "
                    + ", ".join(f"{k}={v}" for k, v in STAGE_TIME.items()) + ")")
    sl.add_argument("--cpus-per-task", type=int, default=1, help="#SBATCH --cpus-per-task: the threads of each run")
    sl.add_argument("--preamble", metavar="FILE", help="lines copied into each script after its #SBATCH lines "
                    "(e.g. module load ...)")
    a = ap.parse_args()
    if a.jobs < 1 or a.jobs > 256:
        raise UsageError(f"--jobs {a.jobs} is out of range; allowed: [1, 256]")
    if not a.fig12_overlap_limit > 0 or math.isinf(a.fig12_overlap_limit):
        raise UsageError(f"--fig12-overlap-limit {a.fig12_overlap_limit:g} is out of range; allowed: > 0, finite")
    if not 1 <= a.wall_static_ratio <= 1e3:
        raise UsageError(f"--wall-static-ratio {a.wall_static_ratio:g} is out of range; allowed: [1, 1000]")
    if not 0 <= a.eta <= 1e3:
        raise UsageError(f"--eta {a.eta:g} 1/kg is out of range; allowed: [0, 1000] 1/kg")
    if not os.path.exists(a.bed):
        raise UsageError(f"--from '{a.bed}' does not exist")
    slurm_opts = [o for o in ("partition", "account", "mem", "time_limit", "preamble") if getattr(a, o)]
    if not a.slurm and (slurm_opts or a.cpus_per_task != 1):
        raise UsageError(f"--{(slurm_opts or ['cpus_per_task'])[0].replace('_', '-')} needs --slurm")
    if a.slurm:
        if not 1 <= a.cpus_per_task <= 1024:
            raise UsageError(f"--cpus-per-task {a.cpus_per_task} is out of range; allowed: [1, 1024]")
        if a.mem and not SLURM_MEM.match(a.mem):
            raise UsageError(f"--mem '{a.mem}' is not a Slurm size (e.g. 2048M, 2G)")
        for o in ("partition", "account"):
            if getattr(a, o) and not SLURM_NAME.match(getattr(a, o)):
                raise UsageError(f"--{o} '{getattr(a, o)}' is not a Slurm name (letters, digits, _ . , + -)")
        time_limits(a.time_limit)
        sbatch_value("--out", os.path.abspath(a.out))
        a.preamble_lines = []
        if a.preamble:
            try:
                a.preamble_lines = open(a.preamble).read().splitlines()
            except (OSError, UnicodeDecodeError) as e:
                raise UsageError(f"--preamble '{a.preamble}' cannot be read: {getattr(e, 'strerror', None) or e}")
    a.out, a.bed, a.bin = os.path.abspath(a.out), os.path.abspath(a.bed), os.path.abspath(a.bin)

    def floats(opt, s):
        try:
            return [float(x) for x in s.split(",")] if s else None
        except ValueError:
            raise UsageError(f"{opt} '{s}' is not a comma-separated list of numbers") from None
    def seeds(s):
        try:
            v = [int(x) for x in s.split(",")]
        except ValueError:
            raise UsageError(f"--seeds '{s}' is not a comma-separated list of integers") from None
        if any(x < 1 for x in v) or len(set(v)) != len(v):
            raise UsageError(f"--seeds '{s}': the seeds must be distinct and at least 1")
        return v
    tasks = build_tasks(a.sweeps, a.out, a.bed, a.after_peak, floats("--masses", a.masses), floats("--v0", a.v0),
                        a.table1_after_peak, a.release_tolerance, a.release_time_step_factor, a.fill_seed,
                        seeds(a.seeds), a.fig12_overlap_limit, a.wall_static_ratio, a.eta)
    argv = a.sweeps + ["--out", a.out, "--from", a.bed, "--bin", a.bin, "--after-peak", f"{a.after_peak:g}",
                       "--table1-after-peak", f"{a.table1_after_peak:g}", "--release-tolerance",
                       f"{a.release_tolerance:g}", "--release-time-step-factor", f"{a.release_time_step_factor:g}"]
    argv += ["--fill-seed", str(a.fill_seed)] if a.fill_seed is not None else []
    argv += ["--seeds", a.seeds] if "ensemble" in a.sweeps else []
    argv += ["--fig12-overlap-limit", f"{a.fig12_overlap_limit:g}"] if "fig12" in a.sweeps else []
    argv += ["--wall-static-ratio", f"{a.wall_static_ratio:.10g}"] if a.wall_static_ratio != 1 else []
    argv += ["--eta", f"{a.eta:.10g}"] if a.eta != ETA else []
    argv += (["--masses", a.masses] if a.masses else []) + (["--v0", a.v0] if a.v0 else [])
    if a.dry_run:
        for t in tasks:
            print(("done  " if t.done() else "to do ") + " ".join(t.command(a.bin, threads_per_job(a.jobs))))
        return 0
    if a.slurm:
        for kind in sorted({t.kind for t in tasks}):
            if not os.access(os.path.join(a.bin, kind), os.X_OK):
                raise UsageError(f"--bin '{a.bin}' has no program {kind} (build first: scripts/build.sh)")
        try:
            os.makedirs(a.out, exist_ok=True)
            write_slurm(os.path.abspath(a.slurm), tasks, argv, a.out, a)
        except OSError as e:
            raise UsageError(f"cannot write '{str(e.filename).removesuffix('.tmp')}': {e.strerror}") from None
        print(f"wrote {a.slurm} and {os.path.join(a.out, 'slurm')}/*.sbatch: submit with: bash {shlex.quote(a.slurm)}")
        return 0
    if a.run_task:
        return run_task(a.run_task, tasks, a.bin)
    os.makedirs(a.out, exist_ok=True)
    if a.collect:
        write_results(a.out, tasks)
        return 0
    return 1 if run(tasks, a.out, a.bin, a.jobs) else 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except UsageError as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
