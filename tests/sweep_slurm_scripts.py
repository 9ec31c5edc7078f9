#!/usr/bin/env python3
"""The Slurm scripts of drivers/sweep.py --slurm, without Slurm: what they ask for and in which order they submit.

- Each stage script (fill, release, impact, collect) carries an #SBATCH line for each option given (partition,
  account, memory, time limit, cpus per task), the preamble's lines after them and before the run, and its log under
  OUT/logs with the job and task ids in the name (a resubmission writes new logs; nothing goes to the repository).
- Every path is quoted: OUT has a space, and the scripts' commands read back with shlex give it whole.
- The submit script runs with a stand-in sbatch (prints "ID;cluster" like sbatch --parsable on a federation, records
  its arguments): each impact array waits for its own release's array task only (afterok:<id>_<index>), so a failed
  release holds back no other release's impacts; the collect job waits for every impact array; the releases from the
  sweep's own fill wait for that fill.
- Bad input (--run-task, Slurm options) gives one line "error: ..." on stderr, exit status 2, no traceback, and
  writes no file.
Usage: sweep_slurm_scripts.py REPO   (works in a temporary folder of its own, removed when the test passes)
"""
import json
import os
import shlex
import shutil
import subprocess
import sys
import tempfile

repo = os.path.abspath(sys.argv[1])
sweep_py = os.path.join(repo, "drivers", "sweep.py")
sys.path.insert(0, os.path.join(repo, "drivers"))
import sweep  # noqa: E402

work = tempfile.mkdtemp(prefix="dpm-sweep slurm-")  # a space in every path below
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL: " + what)


def run(*args, env=None):
    return subprocess.run(["python3", sweep_py] + list(args), capture_output=True, text=True, env=env)


# stand-in programs (the scripts are only written, not run) and a preamble
binary = os.path.join(work, "my bin")
os.makedirs(binary)
for prog in ("fill", "release", "impact"):
    with open(os.path.join(binary, prog), "w") as f:
        f.write("#!/bin/sh\nexit 0\n")
    os.chmod(os.path.join(binary, prog), 0o755)
preamble = os.path.join(work, "pre amble.sh")
with open(preamble, "w") as f:
    f.write("#SBATCH --qos=normal\nmodule load python/3.11\nexport DPM_TEST_PREAMBLE=1\n")

# table1 and fig9 share the 3.4914 kg release (2 + 12 impacts); --fill-seed makes every release wait for the fill
out = os.path.join(work, "sweep out")
submit = os.path.join(work, "sub mit.sh")
sweeps = ["table1", "fig9"]
opts = ["--masses", "3.4914,1.0474,0.5", "--v0", "5,10", "--fill-seed", "3"]
p = run(*sweeps, "--out", out, "--bin", binary, *opts, "--slurm", submit, "--partition", "short", "--account",
        "proj_1", "--mem", "2G", "--time-limit", "02:00:00,impact=30", "--cpus-per-task", "2", "--preamble", preamble)
check(p.returncode == 0 and not p.stderr, f"--slurm exits 0 without message (status {p.returncode}: {p.stderr})")
tasks = sweep.build_tasks(sweeps, out, os.path.join(repo, "data", "fill.restart"), 0.02,
                          [3.4914, 1.0474, 0.5], [5.0, 10.0], fill_seed=3)
stage_runs = {k: [t for t in tasks if t.kind == k] for k in ("fill", "release", "impact")}
expect_time = {"fill": "02:00:00", "release": "02:00:00", "impact": "30", "collect": "00:10:00"}
for stage in ("fill", "release", "impact", "collect"):
    path = os.path.join(out, "slurm", stage + ".sbatch")
    if not os.path.exists(path):
        check(False, f"no {path}")
        continue
    lines = open(path).read().splitlines()
    directives = {}
    for line in lines:
        if line.startswith("#SBATCH "):
            key, _, value = line[len("#SBATCH "):].partition("=")
            directives[key] = shlex.split(value)[0] if value else ""
    want = {"--partition": "short", "--account": "proj_1", "--mem": "2G", "--time": expect_time[stage],
            "--cpus-per-task": "1" if stage == "collect" else "2", "--chdir": out,
            "--job-name": f"dpm-{stage}", "--qos": "normal",  # the last from the preamble
            "--output": os.path.join(out, "logs", "%x-%j.out" if stage == "collect" else "%x-%A_%a.out")}
    for key, value in want.items():
        check(directives.get(key) == value, f"{stage}: #SBATCH {key} is {directives.get(key)!r}, not {value!r}")
    # Slurm reads #SBATCH lines up to the first command: all of them (the preamble's too) come before it
    first_cmd = next(i for i, l in enumerate(lines) if l.strip() and not l.startswith("#"))
    check(all(i < first_cmd for i, l in enumerate(lines) if l.startswith("#SBATCH")),
          f"{stage}: an #SBATCH line after the first command")
    check("module load python/3.11" in lines and lines.index("module load python/3.11") < len(lines) - 1,
          f"{stage}: the preamble's lines are not copied before the run")
    cmd = shlex.split(lines[-1])
    check(cmd[:3] == ["exec", "python3", sweep_py] and cmd[cmd.index("--out") + 1] == out
          and cmd[cmd.index("--bin") + 1] == binary,
          f"{stage}: the command does not give OUT and --bin whole: {lines[-1]}")
    check(cmd[-1] == "--collect" if stage == "collect" else cmd[-2:] == ["--run-task", stage + ":$SLURM_ARRAY_TASK_ID"],
          f"{stage}: the command does not end with its task: {lines[-1]}")
    r = subprocess.run(["bash", "-n", path], capture_output=True, text=True)
    check(r.returncode == 0, f"{stage}: bash -n: {r.stderr}")
check(os.path.isdir(os.path.join(out, "logs")), "OUT/logs not made (Slurm does not make a log's folder)")

# the submit script with a stand-in sbatch that records its arguments
fake = os.path.join(work, "fake bin")
os.makedirs(fake)
record = os.path.join(work, "sbatch.jsonl")
with open(os.path.join(fake, "sbatch"), "w") as f:
    f.write(f"""#!/usr/bin/env python3
import json, os, sys
path = {record!r}
n = sum(1 for _ in open(path)) if os.path.exists(path) else 0
with open(path, "a") as f:
    f.write(json.dumps(sys.argv[1:]) + "\\n")
print(f"{{1000 + n}};cluster")
""")
os.chmod(os.path.join(fake, "sbatch"), 0o755)
env = dict(os.environ, PATH=fake + os.pathsep + os.environ["PATH"])
r = subprocess.run(["bash", submit], capture_output=True, text=True, env=env, cwd=work)
check(r.returncode == 0, f"submit script failed ({r.returncode}): {r.stderr}")
calls = [json.loads(l) for l in open(record)] if os.path.exists(record) else []
jobs = []  # (job id, stage, array indices, dependency)
for i, c in enumerate(calls):
    opt = {a.split("=", 1)[0]: a.split("=", 1)[1] if "=" in a else "" for a in c[:-1]}
    check("--parsable" in opt, f"sbatch call {i} without --parsable")
    stage = os.path.basename(c[-1]).removesuffix(".sbatch")
    check(c[-1] == os.path.join(out, "slurm", stage + ".sbatch"), f"sbatch call {i}: script path {c[-1]!r}")
    idx = []
    for part in filter(None, opt.get("--array", "").split(",")):
        lo, _, hi = part.partition("-")
        idx += list(range(int(lo), int(hi or lo) + 1))
    jobs.append((1000 + i, stage, idx, opt.get("--dependency", "")))
    check(stage == "collect" or not opt.get("--dependency") or opt.get("--kill-on-invalid-dep") == "yes",
          f"sbatch call {i}: a dependency without --kill-on-invalid-dep=yes (a failed run's dependants would pend)")
task_job = {}  # (stage, index) -> job id of the array that holds it
for jid, stage, idx, _ in jobs:
    for i in idx:
        check((stage, i) not in task_job, f"{stage} {i} submitted twice")
        task_job[(stage, i)] = jid
for stage, runs in stage_runs.items():
    check(sorted(i for s, i in task_job if s == stage) == list(range(len(runs))),
          f"{stage}: the arrays do not hold each of the {len(runs)} runs once")
order = [s for _, s, _, _ in jobs]
check(order == sorted(order, key=["fill", "release", "impact", "collect"].index),
      f"stages not submitted in order: {order}")
index = {t.name: (t.kind, i) for runs in stage_runs.values() for i, t in enumerate(runs)}
for jid, stage, idx, dep in jobs:
    if stage in ("release", "impact"):
        # every run of the array needs the same runs, and the dependency names exactly their array tasks
        needs = {tuple(stage_runs[stage][i].deps) for i in idx}
        check(len(needs) == 1, f"{stage} array {idx}: its runs need different runs {needs}")
        want = ",".join(f"afterok:{task_job[index[d]]}_{index[d][1]}" for d in needs.pop())
        check(dep == want, f"{stage} array {idx}: dependency {dep!r}, not {want!r} (its own release/fill only)")
    elif stage == "collect":
        impacts = sorted({j for (s, _), j in task_job.items() if s == "impact"})
        check(dep == "afterany:" + ":".join(map(str, impacts)), f"collect: dependency {dep!r}, not every impact array")
check(len([j for j in jobs if j[1] == "impact"]) == len(stage_runs["release"]),
      "not one impact array per release")

# bad input: one line, status 2, no traceback, no file written
bad = [["--run-task", "impact:99"], ["--run-task", "impact"], ["--run-task", "bogus:0"], ["--run-task", "release:-1"],
       ["--run-task", "impact:x"], ["--slurm", submit + "2", "--mem", "lots"], ["--slurm", submit + "2", "--time-limit",
       "never"], ["--slurm", submit + "2", "--partition", "a b"], ["--partition", "short"],
       ["--slurm", submit + "2", "--preamble", os.path.join(work, "missing")], ["--slurm", submit + "2", "--run-task",
       "impact:0"], ["--jobs", "two"], ["--masses", "1,x"]]
for args in bad:
    fresh = os.path.join(work, "bad out")
    p = run("reduced", "--out", fresh, "--bin", binary, *args)
    lines = p.stderr.splitlines()
    check(p.returncode == 2 and len(lines) == 1 and lines[0].startswith("error: ") and not p.stdout,
          f"{args}: status {p.returncode}, stderr {p.stderr!r}, stdout {p.stdout!r} (want one 'error:' line, 2)")
    check(not os.path.exists(fresh) and not os.path.exists(submit + "2"), f"{args}: wrote files")

if failures:
    print(f"{len(failures)} failed; kept the files in {work}")
    sys.exit(1)
shutil.rmtree(work)
print(f"ok: {len(calls)} sbatch calls, each impact array on its own release's task; {len(bad)} bad inputs refused")
