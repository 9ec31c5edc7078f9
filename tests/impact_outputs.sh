#!/usr/bin/env bash
# The impact's MercuryDPM-style outputs on a short impact from the shipped bed (about 5 s):
#  - --save-count N: impact.data, .fstat and .ene have their frames at the same times;
#  - --fstat-pairs: in each .fstat frame the grain pairs appear twice (i-j and j-i), so the pair lines are twice the
#    pair contacts, which are counted independently from the .data frame of the same step (grains closer than the
#    sum of their radii); the i-j and j-i lines carry opposite normals and equal normal forces, the walls once each;
#  - deltat is minus the spring's length (MercuryDPM's sign), never positive;
#  - the final state is written as impact.restart (our layout, last line 'end <checksum>'), not with --no-restart.
# Usage: impact_outputs.sh IMPACT_PROGRAM BED_RESTART   (works in a temporary folder of its own)
set -u
. "$(dirname "$0")/work_folder.sh"
impact=$1 bed=$2
make_work_folder impact-outputs
args=(--from "$bed" --threads 1 --v0 3 --rest-window 0.001 --after-peak 0.0005 --save-count 2000)
"$impact" "${args[@]}" --fstat-pairs --out "$work/pairs" > "$work/pairs.txt" 2>&1 ||
  { echo "FAIL: impact --fstat-pairs exited $?"; tail -2 "$work/pairs.txt"; exit 1; }
"$impact" "${args[@]}" --no-restart --out "$work/walls" > "$work/walls.txt" 2>&1 ||
  { echo "FAIL: impact --no-restart exited $?"; tail -2 "$work/walls.txt"; exit 1; }
status=0
tail -1 "$work/pairs/impact.restart" | grep -Eq '^end [0-9a-f]{16}$' ||
  { echo "FAIL: impact.restart is missing or does not end with its checksum line"; status=1; }
[ ! -e "$work/walls/impact.restart" ] || { echo "FAIL: --no-restart wrote impact.restart"; status=1; }
python3 - "$work/pairs" "$work/walls" <<'EOF' || status=1
import math, sys
from collections import defaultdict

def fstat_frames(path):
    frames, cur, header = [], None, 0
    for line in open(path):
        if line.startswith("#"):
            if header == 0:
                cur = {"time": float(line.split()[1]), "lines": []}
                frames.append(cur)
            header = (header + 1) % 3
            continue
        v = line.split()
        cur["lines"].append((int(v[1]), int(v[2]), [float(x) for x in v[3:]]))
    return frames

def data_frames(path):
    frames, it = [], iter(open(path))
    for head in it:
        n, t = int(head.split()[0]), float(head.split()[1])
        grains = [tuple(float(x) for x in next(it).split()[:7]) for _ in range(n)]
        frames.append((t, grains))
    return frames

def pair_contacts(grains):
    """Unordered pairs closer than the sum of their radii (a cell grid of the largest diameter)."""
    size = 2 * max(g[6] for g in grains)
    cells = defaultdict(list)
    for k, g in enumerate(grains):
        cells[(math.floor(g[0] / size), math.floor(g[1] / size), math.floor(g[2] / size))].append(k)
    pairs = set()
    for (cx, cy, cz), members in cells.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for b in cells.get((cx + dx, cy + dy, cz + dz), ()):
                        for a in members:
                            if a < b:
                                ga, gb = grains[a], grains[b]
                                d2 = sum((ga[i] - gb[i]) ** 2 for i in range(3))
                                if d2 < (ga[6] + gb[6]) ** 2:
                                    pairs.add((a, b))
    return pairs

fail = False
def check(ok, what):
    global fail
    if not ok:
        print("FAIL:", what)
        fail = True

out, walls_only = sys.argv[1], sys.argv[2]
fstat = fstat_frames(out + "/impact.fstat")
data = data_frames(out + "/impact.data")
ene = [float(l.split()[0]) for l in open(out + "/impact.ene") if l.split() and l.split()[0] != "time"]
check(len(fstat) >= 2, f"{len(fstat)} .fstat frames, expected at least 2")
check([f["time"] for f in fstat] == [t for t, _ in data] == ene,
      ".data, .fstat and .ene frame times differ: --save-count must put them in step")
for f, (t, grains) in zip(fstat, data):
    lines = {}
    wall_keys = set()
    for i, j, v in f["lines"]:
        check(v[4] <= 0, f"t = {t}: deltat {v[4]} of {i}-{j} is positive (MercuryDPM writes minus the spring's length)")
        if j < 0:
            check((i, j) not in wall_keys, f"t = {t}: wall contact {i} {j} written twice")
            wall_keys.add((i, j))
        else:
            check((i, j) not in lines, f"t = {t}: pair line {i} {j} written twice")
            lines[(i, j)] = v
    contacts = pair_contacts(grains)
    check(len(contacts) > 1000, f"t = {t}: only {len(contacts)} pair contacts in the bed")
    check(len(lines) == 2 * len(contacts),
          f"t = {t}: {len(lines)} pair lines for {len(contacts)} pair contacts (expected twice as many)")
    check(set(lines) == {(a, b) for a, b in contacts} | {(b, a) for a, b in contacts},
          f"t = {t}: the pair lines do not name the overlapping pairs of the .data frame, both ways")
    for (i, j), v in lines.items():
        w = lines.get((j, i))
        if w is None:
            continue
        # the same numbers written twice: fn exactly equal, the normals exactly negated
        if w[5] != v[5] or any(w[k] != -v[k] for k in (7, 8, 9)):
            check(False, f"t = {t}: {i}-{j} and {j}-{i}: fn {v[5]} / {w[5]}, n {v[7:10]} / {w[7:10]}")
            break
    check(len(wall_keys) > 100, f"t = {t}: only {len(wall_keys)} wall contacts")
    print(f"t = {t}: {len(contacts)} pair contacts, {len(lines)} pair lines, {len(wall_keys)} wall lines")
# without --fstat-pairs: the wall contacts only, the same ones
w = fstat_frames(walls_only + "/impact.fstat")
check(all(j < 0 for f in w for _, j, _ in f["lines"]), "without --fstat-pairs the .fstat holds pair lines")
check([sorted((i, j) for i, j, _ in f["lines"]) for f in w] ==
      [sorted((i, j) for i, j, _ in f["lines"] if j < 0) for f in fstat],
      "the wall lines differ with and without --fstat-pairs")
sys.exit(1 if fail else 0)
EOF
[ $status = 0 ] && echo "ok: pairs twice, walls once, frames in step, deltat <= 0, impact.restart as asked"
exit $status
