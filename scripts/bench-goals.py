#!/usr/bin/env python3
"""The performance goals, evaluated on the runs of scripts/bench-table.sh (default build, the contact law of this
processor), as Markdown. Ratios are formed within each round (interleaved runs of one invocation) and their median
is quoted beside the ratio of the medians. PAIR_CSV (optional): two one-thread runs of the bed at once per round,
the machine's ceiling for two cores, against which the two-thread figure is also read.
Usage: bench-goals.py BENCH_CSV LIGGGHTS_CSV [PAIR_CSV]"""
import csv, statistics, sys

rows = [r for r in csv.DictReader(open(sys.argv[1])) if r['build'] == 'default']
lig = {(r['round'], r['processes']): float(r['particle_steps_per_s']) for r in csv.DictReader(open(sys.argv[2]))}
med = statistics.median
BED = 12568


def case(threads, n=BED, projectile=0.0):
    """The runs of one configuration, by round."""
    return {r['round']: r for r in rows
            if int(r['threads']) == threads and int(r['N']) in (n, n + 1) and float(r['projectile_m']) == projectile}


def rate(r):
    return float(r['particle_steps_per_s'])


def ratios(a, b):
    """Per-round ratios a/b and the ratio of the medians."""
    per = [rate(a[k]) / rate(b[k]) for k in a if k in b]
    return med(per), med(rate(x) for x in a.values()) / med(rate(x) for x in b.values()), per


def fmt(per):
    return ", ".join(f"{x:.2f}" for x in per)


out = ["| goal | measured (median of per-round ratios; ratio of medians; each round) | met? |", "|---|---|---|"]
bed1, bed2 = case(1), case(2)
# one core against LIGGGHTS
per = [rate(bed1[k]) / lig[(k, '1')] for k in bed1 if (k, '1') in lig]
out.append(f"| one core >= 2x LIGGGHTS (one process) | {med(per):.2f}x; "
           f"{med(rate(r) for r in bed1.values()) / med(v for (k, p), v in lig.items() if p == '1'):.2f}x; {fmt(per)} "
           f"| {'yes' if med(per) >= 2 else 'no'} |")
m, mm, per = ratios(bed2, bed1)
out.append(f"| two threads >= 1.8x one | {m:.2f}x; {mm:.2f}x; {fmt(per)} | {'yes' if m >= 1.8 else 'no'} |")
# impacts against the bed at rest
cells, ok = [], True
for t, bed in ((1, bed1), (2, bed2)):
    for proj in (0.005, 0.04):
        m, mm, per = ratios(case(t, projectile=proj), bed)
        ok &= m >= 0.8
        cells.append(f"{t} thread{'s' if t > 1 else ''}, {proj * 1000:.0f} mm: {100 * m:.0f} % ({fmt(per)})")
out.append(f"| impact >= 80 % of the bed at rest | {'; '.join(cells)} | {'yes' if ok else 'no'} |")
# 40 mm against 5 mm beyond the extra contacts: cost per particle-step c = a + b C with C the contacts per particle
# averaged over the timed steps; a and b from the bed at rest and the 5 mm impact of the same round
def beyond(t, bed, share=lambda r: 1.0):
    """Per round: the 40 mm impact's cost beyond the fit, and against the 5 mm impact's; the cost of each run taken
    as its cost per particle-step x share(run)."""
    p5, p40 = case(t, projectile=0.005), case(t, projectile=0.04)
    excess, plain = [], []
    for k in p40:
        if k not in p5 or k not in bed:
            continue
        c = {n: (1e9 / rate(x[k]) * share(x[k]), float(x[k]['contacts_mean_per_particle'])) for n, x in
             (('bed', bed), ('5', p5), ('40', p40))}
        b = (c['bed'][0] - c['5'][0]) / (c['bed'][1] - c['5'][1])
        predicted = c['5'][0] + max(b, 0.0) * (c['40'][1] - c['5'][1])
        excess.append(c['40'][0] / predicted - 1)
        plain.append(c['40'][0] / c['5'][0] - 1)
    return excess, plain


def signed(xs):
    return ', '.join(f'{100 * x:+.1f}' for x in xs)


cells, verdicts = [], []
for t, bed in ((1, bed1), (2, bed2)):
    excess, plain = beyond(t, bed)
    verdicts.append(0 if med(excess) <= 0 else 1 if med(excess) <= 0.05 else 2)
    cells.append(f"{t} thread{'s' if t > 1 else ''}: {100 * med(excess):+.1f} % beyond the contacts "
                 f"({signed(excess)}), {100 * med(plain):+.1f} % in all")
out.append("| 40 mm no dearer than 5 mm beyond its extra contacts | "
           f"{'; '.join(cells)} | {['yes', 'within the noise of a round (5 %)', 'no'][max(verdicts)]} |")
# where the 40 mm impact's excess lies: the same fit without the neighbour search, and that search's cost
decomposed = []
if all(r.get('neighbours_pct') and r.get('rebuilds') for r in rows):
    def search(r):
        return float(r['neighbours_pct']) / 100

    for t, bed in ((1, bed1), (2, bed2)):
        excess, _ = beyond(t, bed, lambda r: 1 - search(r))
        ns = {p: med(1e9 / rate(r) * search(r) for r in case(t, projectile=p).values()) for p in (0.005, 0.04)}
        builds = {p: med(1000 * int(r['rebuilds']) / int(r['steps']) for r in case(t, projectile=p).values())
                  for p in (0.005, 0.04)}
        decomposed.append(f"{t} thread{'s' if t > 1 else ''}: {100 * med(excess):+.1f} % beyond the contacts "
                          f"({signed(excess)}) without the neighbour search, which costs {ns[0.04]:.1f} ns per "
                          f"particle-step for 40 mm against {ns[0.005]:.1f} for 5 mm ({builds[0.04]:.1f} against "
                          f"{builds[0.005]:.1f} rebuilds per 1000 steps, full ones and filterings)")
# linear in N
cells, ok = [], True
for t, bed in ((1, bed1), (2, bed2)):
    for f in (10, 100):
        wide = case(t, n=BED * f)
        if not wide:
            continue
        m, mm, per = ratios(wide, bed)
        ok &= abs(m - 1) <= 0.2
        mem = med(float(r['bytes_per_particle']) for r in wide.values())
        cells.append(f"{t} thread{'s' if t > 1 else ''}, {f}x: {100 * m:.0f} % ({fmt(per)}), {mem:.0f} B/grain")
out.append(f"| cost linear in N: within 20 % of the bed at 10x and 100x | {'; '.join(cells) or 'not run'} | "
           f"{('yes' if ok else 'no') if cells else 'not run'} |")
if decomposed:
    out.append("")
    out.append("The 40 mm goal's fit applied to the cost without the neighbour search (bench's neighbours_pct "
               "removed from every run), medians of the rounds: " + "; ".join(decomposed) + ".")
# The least any Verlet list pays for the grains' motion: a grain re-listed each time it has moved half the skin (the
# grains' path from their summed speed), at this code's cost per particle of a full build (which also re-orders,
# carries the springs and makes the wall lists). The 40 mm impact's re-listings beyond the 5 mm one's, at that cost,
# against the 40 mm impact's cost per particle-step.
if all(r.get('grain_path_m') and r.get('full_build_ms') for r in rows):
    bounds = []
    for t in (1, 2):
        p5, p40 = case(t, projectile=0.005), case(t, projectile=0.04)
        per, parts = [], []
        for k in p40:
            if k not in p5:
                continue
            a, b = p40[k], p5[k]
            relist = {n: float(x['grain_path_m']) / (0.5 * float(x['skin_m'])) / int(x['steps']) for n, x in
                      (('40', a), ('5', b))}
            perGrain = float(a['full_build_ms']) * 1e-3 / int(a['N'])  # s per particle re-listed
            extra = (relist['40'] - relist['5']) * perGrain / int(a['N'])  # s per particle-step
            per.append(extra * rate(a))
            parts.append((relist['40'], relist['5'], 1e9 * perGrain, float(a['full_build_ms']),
                          float(a['filtering_ms']), float(a['listed_build_ms'])))
        if per:
            m = lambda i: med(x[i] for x in parts)
            bounds.append(f"{t} thread{'s' if t > 1 else ''}: {100 * med(per):+.1f} % ({signed(per)}); "
                          f"{m(0):.0f} against {m(1):.0f} re-listings per step, {m(2):.0f} ns per particle (40 mm: full "
                          f"builds {m(3):.2f} ms, filterings {m(4):.2f} ms, the listed particles' own builds {m(5):.2f} "
                          f"ms each)")
    if bounds:
        out.append("")
        out.append("The least a Verlet list pays for the 40 mm impact's grain motion beyond the 5 mm one's (a grain "
                   "re-listed only when it has itself moved half the skin, at this code's cost per particle of a "
                   "full build; the grains' path from their summed speed), in % of the 40 mm impact's cost, medians "
                   "of the rounds: " + "; ".join(bounds) + ".")
if len(sys.argv) > 3:
    # per round: the two copies' sum over the one-thread run alone, and the two threads' share of that sum
    together = {}
    for r in csv.DictReader(open(sys.argv[3])):
        together[r['round']] = together.get(r['round'], 0.0) + float(r['particle_steps_per_s'])
    ceiling = [together[k] / rate(bed1[k]) for k in bed1 if k in together]
    share = [rate(bed2[k]) / together[k] for k in bed2 if k in together]
    if ceiling:
        out.append("")
        out.append(f"The machine's two cores on independent work (two one-thread runs of the bed at once, each round): "
                   f"together {med(ceiling):.2f}x one run alone ({fmt(ceiling)}). The two threads of one run did "
                   f"{100 * med(share):.0f} % of what the two copies did together ({', '.join(f'{100 * x:.0f}' for x in share)} %): "
                   f"1.8x one run alone, the two-thread goal, is {180 / med(ceiling):.0f} % of that ceiling.")
steal = [float(r['steal_pct']) for r in rows if r.get('steal_pct')]
if steal:
    out.append("")
    out.append(f"CPU time stolen by the hypervisor during these runs (bench's steal_pct): median {med(steal):.1f} %, "
               f"largest {max(steal):.1f} %. Other guests of a shared machine also slow a run without stealing (caches, "
               "memory bandwidth), so a quiet steal figure does not prove a quiet machine.")
print("\n".join(out))
