#!/usr/bin/env bash
# Throughput against the bed's size: the benchmark bed tiled 1x1 to 10x10 (12 568 to 1 256 800 grains, every other
# copy mirrored, settled 100 steps), each timed over about 12 million particle-steps, beside each bed's working set (the
# bytes a step reads or writes, from bench). It shows where the cost per grain steps up: when the working set
# outgrows the last-level cache (docs/performance.md, "Throughput against the bed's size").
# Rounds are outermost, as in bench-table.sh. Writes docs/bench-sizes.csv (every run) and docs/bench-sizes.md
# (medians). About 4 minutes a round and thread count on 2 cores. The bed: data/bed-12568.txt.
# Usage: scripts/bench-sizes.sh [ROUNDS (3)] [THREADS (1)]   e.g. scripts/bench-sizes.sh 3 "1 2"
set -eu
cd "$(dirname "$0")/.."
rounds=${1:-3}
threads=${2:-1}
bed=data/bed-12568.txt
scripts/build.sh >/dev/null
csv=docs/bench-sizes.csv
rm -f "$csv.tmp"
for r in $(seq "$rounds"); do
  for t in $threads; do
    for tile in "1 1" "2 1" "2 2" "3 2" "4 2" "5 2" "5 4" "10 10"; do
      read -r tx ty <<< "$tile"
      steps=$(( 12000000 / (tx * ty * 12568) + 100 ))
      build/bench --from "$bed" --threads "$t" --tile "$tx" "$ty" --settle 100 --warmup 20 --steps "$steps" \
        --csv "$csv.tmp" > /dev/null
      sed -i "\$s/\$/,$r/" "$csv.tmp"
    done
  done
done
{ head -1 "$csv.tmp" | sed 's/$/,round/'; grep -v '^N,' "$csv.tmp"; } > "$csv"
rm -f "$csv.tmp"
python3 - "$csv" "$rounds" > docs/bench-sizes.md <<'PY'
import csv, sys, statistics
rows = list(csv.DictReader(open(sys.argv[1])))
groups = {}
for r in rows:
    groups.setdefault((int(r['threads']), int(r['N'])), []).append(r)
print("| threads | grains | tile | working set per grain | working set | particle-timesteps/s (median) | vs 12 568 | each round |")
print("|---|---|---|---|---|---|---|---|")
base = {}
for (t, n), g in sorted(groups.items()):
    rate = statistics.median(float(r['particle_steps_per_s']) for r in g)
    base.setdefault(t, rate)
    ws = statistics.median(float(r['working_set_bytes_per_particle']) for r in g)
    each = ", ".join(f"{float(r['particle_steps_per_s']):.3g}" for r in g)
    print(f"| {t} | {n} | {g[0]['tile_x']}x{g[0]['tile_y']} | {ws:.0f} B | {ws * n / 1e6:.1f} MB | {rate:.3e} | "
          f"{rate / base[t]:.2f} | {each} |")
print(f"\nMedians of {sys.argv[2]} rounds (`scripts/bench-sizes.sh`; the SIMD variant: {rows[0]['simd']}).")
PY
cat docs/bench-sizes.md
