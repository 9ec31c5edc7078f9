#!/usr/bin/env python3
"""Plot docs/bench.csv (written by scripts/bench-table.sh): throughput against grains for each build and thread
count, medians of the runs, LIGGGHTS as reference lines. Usage: plot-bench.py CSV PNG LIGGGHTS1 LIGGGHTS2"""
import csv, statistics, subprocess, sys

rows = list(csv.DictReader(open(sys.argv[1])))
png, l1, l2 = sys.argv[2], sys.argv[3], sys.argv[4]
series = {}
for r in rows:
    if float(r['projectile_m']) != 0:
        continue
    series.setdefault((r['build'], r['threads']), {}).setdefault(int(r['N']), []).append(float(r['particle_steps_per_s']))
data, plots = [], []
names = {"default": "default build", "sse2": "default build, DPM_SIMD=sse2", "native": "-march=native build"}
for (build, threads), pts in sorted(series.items()):
    block = "\n".join(f"{n} {statistics.median(v)}" for n, v in sorted(pts.items()))
    data.append(f"$d{len(data)} << EOD\n{block}\nEOD")
    style = {"default": "dt 1", "sse2": "dt 3"}.get(build, "dt 2")
    plots.append(f"$d{len(plots)} w lp lw 2 {style} t '{names.get(build, build)}, {threads} thread{'s' if threads != '1' else ''}'")
script = "\n".join(data) + f"""
set terminal pngcairo size 1000,640 noenhanced
set output '{png}'
set logscale x
set xrange [8000:2000000]
set yrange [0:*]
set xlabel 'grains N'
set ylabel 'particle-timesteps per second'
set key outside below maxrows 4
set title 'Throughput against N (shared bed; 10x and 100x wider boxes of mirrored copies)'
plot {", ".join(plots)}, {l1} w l lc rgb 'gray' lw 2 t 'LIGGGHTS, 1 process', {l2} w l lc rgb 'black' lw 2 t 'LIGGGHTS, 2 processes'
"""
subprocess.run(["gnuplot"], input=script.encode(), check=True)
