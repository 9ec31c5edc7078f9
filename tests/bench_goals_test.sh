#!/usr/bin/env bash
# scripts/bench-goals.py on synthetic runs whose goals are known. Two rounds; in the second every configuration runs
# 20 % slower, which ratios formed within a round must not see. One thread: the bed at rest costs
# 200 ns per particle-step with 2.5 contacts per grain (time-averaged), the 5 mm impact 180 ns with 1.5, so a contact
# costs 20 ns on a base of 150 ns, and the 40 mm impact with 2.0 contacts would cost 190 ns: it is given 209 ns,
# 10 % beyond its contacts (goal not met). Two threads: everything at 1/1.9 of that cost, but the 40 mm impact at
# 99 % of its prediction (met). LIGGGHTS runs 2e6 particle-timesteps/s on one process (round 1), so one core is at
# 1e9 / 200 ns = 5e6, 2.5x. The 10x bed runs at 85 % of the bed, the 100x bed at 75 % on two threads (not met).
# The impacts' neighbour search shares give a known decomposition of the 40 mm excess (below).
# Usage: bench_goals_test.sh BENCH_GOALS_PY   (works in a temporary folder of its own, removed when the test passes)
set -eu
. "$(dirname "$0")/work_folder.sh"
goals=$1
make_work_folder bench-goals
fail() { echo "FAIL: $*"; exit 1; }
python3 - "$work/bench.csv" "$work/lig.csv" <<'PY'
import sys
rows = ["N,threads,projectile_m,steps,particle_steps_per_s,contacts_mean_per_particle,bytes_per_particle,"
        "neighbours_pct,rebuilds,skin_m,grain_path_m,full_build_ms,filtering_ms,listed_build_ms,build,round"]
for rnd, slow in ((1, 1.0), (2, 0.8)):
    for t, speed in ((1, 1.0), (2, 1.9)):
        # (N, projectile, ns per particle-step, contacts, neighbour search %, rebuilds per 1000 steps)
        cases = [(12568, 0, 200, 2.5, 0, 0), (12569, 0.005, 180, 1.5, 10, 16),
                 (12569, 0.04, 209 if t == 1 else 190 * 0.99, 2.0, 100 * 9.9 / 209, 27),
                 (125680, 0, 200 / 0.85, 2.4, 0, 0), (1256800, 0, 200 / (0.9 if t == 1 else 0.75), 2.3, 0, 0)]
        for n, p, ns, c, search, builds in cases:
            # the grains' path: 60 re-listings per step at half a 0.5 mm skin for 40 mm, 5 for 5 mm; a full build
            # 200 ns per particle (250 in the slower round)
            path = {0.04: 60, 0.005: 5}.get(p, 0) * 1000 * 0.25e-3
            search_cols = f"0.0005,{path},{200e-9 * n * 1e3 / slow:.6f},0.3,0.4"
            rows.append(f"{n},{t},{p},1000,{1e9 / ns * speed * slow:.6e},{c},1000,{search!r},{builds},{search_cols},default,{rnd}")
            rows.append(f"{n},{t},{p},1000,1,{c},1000,0,0,{search_cols},sse2,{rnd}")  # other builds are not evaluated
open(sys.argv[1], "w").write("\n".join(rows) + "\n")
open(sys.argv[2], "w").write("round,processes,particle_steps_per_s\n1,1,2e6\n1,2,3.8e6\n2,1,1.6e6\n2,2,3.04e6\n")
PY
out=$(python3 "$goals" "$work/bench.csv" "$work/lig.csv") || fail "bench-goals.py exited with status $?"
echo "$out"
line() { echo "$out" | grep -F -- "$1" || fail "no line for: $1"; }
line "one core >= 2x LIGGGHTS" | grep -qF "| 2.50x; 2.50x; 2.50, 2.50 | yes |" || fail "one core: 2.50x, met"
line "two threads >= 1.8x one" | grep -qF "| 1.90x; 1.90x; 1.90, 1.90 | yes |" || fail "two threads: 1.90x, met"
line "impact >= 80 %" | grep -qF "1 thread, 40 mm: 96 % (0.96, 0.96)" || fail "40 mm impact at 200/209 of the bed"
forty=$(line "40 mm no dearer")
echo "$forty" | grep -qF "1 thread: +10.0 % beyond the contacts (+10.0, +10.0), +16.1 % in all" ||
  fail "one thread: 209 ns against 190 predicted, 180 for 5 mm"
echo "$forty" | grep -qF "2 threads: -1.0 % beyond the contacts" || fail "two threads: 99 % of the prediction"
echo "$forty" | grep -qF "| no |" || fail "the 40 mm goal is not met on one thread"
# without the neighbour search (10 % of the 5 mm impact's cost, 9.9 of the 209 ns of the 40 mm one's), one thread:
# the bed 200 ns, 5 mm 162, so a contact costs 38 ns and 40 mm would cost 181; it costs 199.1 (+10.0 %). Two threads:
# 188.1 x (1 - 9.9 / 209) = 179.2 against 181 (-1.0 %)
search=$(line "without the neighbour search")
echo "$search" | grep -qF "1 thread: +10.0 % beyond the contacts (+10.0, +10.0) without the neighbour search" ||
  fail "one thread without the neighbour search: 199.1 ns against 181"
echo "$search" | grep -qF "2 threads: -1.0 % beyond the contacts (-1.0, -1.0) without the neighbour search" ||
  fail "two threads without the neighbour search: 179.2 ns against 181"
echo "$search" | grep -qF "(27.0 against 16.0 rebuilds per 1000 steps, full ones and filterings)" || fail "rebuilds per 1000 steps"
# the least a Verlet list pays for the 40 mm impact's motion: 55 re-listings per step beyond the 5 mm impact's at 200
# ns per particle (250 ns in the slower round, which also runs 20 % slower): 55 x 200 ns / 12 569 = 0.875 ns per
# particle-step, 0.4 % of 209 ns (one thread) and 0.9 % of 99 ns (two threads)
least=$(line "The least a Verlet list pays")
echo "$least" | grep -qF "1 thread: +0.4 % (+0.4, +0.4); 60 against 5 re-listings per step" || fail "one thread: +0.4 %"
echo "$least" | grep -qF "2 threads: +0.9 % (+0.9, +0.9)" || fail "two threads: +0.9 %"
linear=$(line "cost linear in N")
echo "$linear" | grep -qF "2 threads, 100x: 75 %" || fail "two threads, 100x at 75 %"
echo "$linear" | grep -qF "| no |" || fail "75 % is outside 20 %"
# the two cores' ceiling: two one-thread copies at 90 % of the one-thread bed's rate each (4.5e6 and 3.6e6 in the
# slower round): together 1.80x one run alone; two threads (1.9x) did 106 % of that, and 1.8x is 100 % of it
printf 'round,copy,particle_steps_per_s\n1,a,4.5e6\n1,b,4.5e6\n2,a,3.6e6\n2,b,3.6e6\n' > "$work/pair.csv"
pairOut=$(python3 "$goals" "$work/bench.csv" "$work/lig.csv" "$work/pair.csv") || fail "bench-goals.py with the pair CSV"
echo "$pairOut" | grep -qF "together 1.80x one run alone (1.80, 1.80). The two threads of one run did 106 % of what the two copies did together (106, 106 %): 1.8x one run alone, the two-thread goal, is 100 % of that ceiling." ||
  fail "the ceiling: 1.80x, two threads at 106 % of it"
echo "$out" | grep -qF "two cores on independent work" && fail "no ceiling without the pair CSV"
echo "ok: every goal evaluated as constructed"
