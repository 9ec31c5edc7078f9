"""The fits the report delegates to the project's `analyse` CLI: one call per fit, its JSON read back, and the CSV
tables it is given."""
import csv
import json
import os
import re
import subprocess


class Fit:
    def __init__(self, name, label):
        self.name, self.label = name, label
        self.ok, self.params, self.message, self.commands, self.stdout, self.note = False, {}, "", [], "", ""

    def get(self, key):
        v = self.params.get(key)
        return v if isinstance(v, (int, float)) else float("nan")

    def as_json(self):
        return {"ok": self.ok, "label": self.label, "message": self.message, "note": self.note,
                "command": self.commands[-1] if self.commands else None, "params": self.params}


class Analyse:
    def __init__(self, path, workdir):
        self.path, self.workdir = path, workdir
        self.available = path is not None and os.path.isfile(path) and os.access(path, os.X_OK)

    def run(self, fit, args, json_name):
        """One analyse call; on success fit.params is its --out JSON. Returns True on success."""
        out = self.workdir / json_name
        cmd = [str(self.path)] + [str(a) for a in args] + ["--out", str(out)]
        fit.commands.append(" ".join(_shell_quote(c) for c in cmd))
        if not self.available:
            fit.ok, fit.message = False, "analyse binary not found or not executable: %s" % self.path
            return False
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=str(self.workdir))
        except (OSError, subprocess.TimeoutExpired) as e:
            fit.ok, fit.message = False, "analyse could not run: %s" % e
            return False
        fit.stdout = p.stdout.strip()
        if p.returncode != 0:
            lines = [ln for ln in (p.stderr.strip() + "\n" + p.stdout.strip()).splitlines() if ln.strip()]
            fit.ok = False
            fit.message = "analyse exited with status %d: %s" % (p.returncode, lines[0] if lines else "(no message)")
            return False
        try:
            with open(out) as fh:
                fit.params = json.load(fh)
        except (OSError, ValueError) as e:
            fit.ok, fit.message = False, "analyse succeeded but its JSON %s is unreadable: %s" % (out, e)
            return False
        fit.ok, fit.message = True, ""
        return True


def _shell_quote(s):
    return s if re.match(r"^[A-Za-z0-9_./=:+-]+$", s) else "'" + s.replace("'", "'\\''") + "'"


def write_csv(path, header, rows):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for r in rows:
            w.writerow(["%.12g" % x if isinstance(x, float) else x for x in r])
