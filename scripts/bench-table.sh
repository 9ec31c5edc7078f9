#!/usr/bin/env bash
# The performance table of docs/performance.md: throughput against the number of grains (the benchmark bed, and boxes
# 10x and 100x wider holding mirrored copies of it), threads, and during an impact (5 mm and 40 mm projectiles), for
# the default build and the opt-in -march=native benchmark build, beside LIGGGHTS measured in the same rounds.
# Each configuration runs ROUNDS times (default 3), interleaved round by round; the CSV keeps every run, the Markdown
# table the medians and the performance goals (scripts/bench-goals.py).
# Each round also runs two one-thread copies of the benchmark bed at once (default build): what the machine's two
# cores give to independent work, the ceiling against which two threads are read.
# The bed: data/bed-12568.txt; LIGGGHTS: scripts/liggghts/run.
# Writes docs/bench.csv, docs/bench-liggghts.csv, docs/bench-pair.csv, docs/bench-table.md and docs/throughput.png
# (gnuplot). About 35 minutes on 2 cores.
# Usage: scripts/bench-table.sh [ROUNDS] [BUILDS]   (BUILDS: a subset of "default sse2 native", the default all
# three; "default" alone takes about a sixth of the time)
set -eu
cd "$(dirname "$0")/.."
rounds=${1:-3}
builds=${2:-default sse2 native}
bed=data/bed-12568.txt
scripts/build.sh >/dev/null
if [[ " $builds " == *" native "* ]]; then
  cmake -S . -B build-native -DCMAKE_BUILD_TYPE=Release -DDPM_NATIVE=ON -DDPM_BUILD_TESTS=OFF >/dev/null
  cmake --build build-native -j"$(nproc)" --target bench >/dev/null
fi
csv=docs/bench.csv
lig=docs/bench-liggghts.csv
pair=docs/bench-pair.csv
rm -f "$csv.tmp"
echo "round,processes,particle_steps_per_s" > "$lig.tmp"
echo "round,copy,particle_steps_per_s" > "$pair.tmp"
median() { sort -g | awk '{a[NR]=$1} END{print (NR%2)?a[(NR+1)/2]:(a[NR/2]+a[NR/2+1])/2}'; }
one() { # build label threads liggghts-figure round bench-args... (DPM_SIMD from the environment)
  local build=$1 label=$2 t=$3 l=$4 r=$5; shift 5
  "$build/bench" --from "$bed" --threads "$t" --liggghts "$l" --csv "$csv.tmp" "$@" > /dev/null
  sed -i "\$s/\$/,$label,$r/" "$csv.tmp"
}
# Rounds outermost: each round runs LIGGGHTS and every configuration once, so that a slow spell of the machine
# touches all configurations alike instead of all the runs of one (ratios are formed within a round).
for r in $(seq "$rounds"); do
  l1=$(scripts/liggghts/run 1 5000 | awk '{print $(NF-1)}')
  l2=$(scripts/liggghts/run 2 5000 | awk '{print $(NF-1)}')
  printf '%s,1,%s\n%s,2,%s\n' "$r" "$l1" "$r" "$l2" >> "$lig.tmp"
  # two independent one-thread runs at once (the bench's last line ends with its particle-timesteps/s)
  build/bench --from "$bed" --steps 5000 > "$pair.a" & build/bench --from "$bed" --steps 5000 > "$pair.b"; wait
  for c in a b; do echo "$r,$c,$(tail -1 "$pair.$c" | awk '{print $(NF-1)}')" >> "$pair.tmp"; done
  rm -f "$pair.a" "$pair.b"
  # label:build:law -- default: the contact law for the widest instruction set this processor has; sse2: the same
  # build held to the x86-64 baseline, what a processor without AVX gets; native: -march=native
  for cfg in default:build:auto sse2:build:sse2 native:build-native:auto; do
    IFS=: read -r label b DPM_SIMD <<< "$cfg"
    [[ " $builds " == *" $label "* ]] || continue
    export DPM_SIMD
    for t in 1 2; do
      l=$l1; [ "$t" = 2 ] && l=$l2
      one "$b" "$label" "$t" "$l" "$r" --steps 5000
      one "$b" "$label" "$t" "$l" "$r" --steps 600 --tile 5 2 --settle 200 --warmup 50
      one "$b" "$label" "$t" "$l" "$r" --steps 150 --tile 10 10 --settle 100 --warmup 20
      one "$b" "$label" "$t" "$l" "$r" --steps 3000 --projectile 0.005
      one "$b" "$label" "$t" "$l" "$r" --steps 3000 --projectile 0.04
    done
  done
done
L1=$(grep ',1,' "$lig.tmp" | cut -d, -f3 | median) L2=$(grep ',2,' "$lig.tmp" | cut -d, -f3 | median)
echo "LIGGGHTS medians: 1 process $L1, 2 processes $L2"
{ head -1 "$csv.tmp" | sed 's/$/,build,round/'; grep -v '^N,' "$csv.tmp"; } > "$csv"
mv "$lig.tmp" "$lig"
mv "$pair.tmp" "$pair"
rm -f "$csv.tmp"
# medians per configuration, as Markdown
python3 - "$csv" > docs/bench-table.md <<'PY'
import csv, sys, statistics
rows = list(csv.DictReader(open(sys.argv[1])))
groups = {}
for r in rows:
    key = (f"{r['build']} ({r['simd']})", int(r['threads']), int(r['N']), float(r['projectile_m']))
    groups.setdefault(key, []).append(r)
print("| build (law) | threads | grains | projectile | particle-timesteps/s | ratio to LIGGGHTS | vs 12 568 at rest | forces / neighbours / integration / walls % | contacts per particle (mean over the timed steps) | rebuilds per 1000 steps | bytes per grain |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
base = {}
for key in sorted(groups):
    g = groups[key]
    rate = statistics.median(float(r['particle_steps_per_s']) for r in g)
    if key[2] == 12568 and key[3] == 0: base[(key[0], key[1])] = rate
for key in sorted(groups, key=lambda k: (k[0], k[1], k[3], k[2])):
    g = groups[key]
    med = lambda f: statistics.median(float(r[f]) for r in g)
    rate = med('particle_steps_per_s')
    ratio = statistics.median(float(r['ratio_liggghts']) for r in g if r['ratio_liggghts'])
    rel = rate / base[(key[0], key[1])]
    steps = med('steps')
    proj = "none" if key[3] == 0 else f"{key[3]*1000:.0f} mm"
    print(f"| {key[0]} | {key[1]} | {key[2]} | {proj} | {rate:.3e} | {ratio:.2f} | {rel:.2f} | {med('forces_pct'):.0f} / {med('neighbours_pct'):.0f} / {med('integration_pct'):.0f} / {med('walls_pct'):.0f} | {med('contacts_mean_per_particle'):.2f} | {1000*med('rebuilds')/steps:.1f} | {med('bytes_per_particle'):.0f} |")
PY
# the plot: throughput against N for each build and thread count, LIGGGHTS as reference lines
command -v gnuplot >/dev/null && python3 scripts/plot-bench.py "$csv" docs/throughput.png "$L1" "$L2"
echo "LIGGGHTS medians of $rounds runs: 1 process $L1, 2 processes $L2" >> docs/bench-table.md
# the performance goals, evaluated on these runs
{ echo; python3 scripts/bench-goals.py "$csv" "$lig" "$pair"; } >> docs/bench-table.md
cat docs/bench-table.md
