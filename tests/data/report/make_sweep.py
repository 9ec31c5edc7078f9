#!/usr/bin/env python3
"""Writes a tiny synthetic SWEEP_OUT for tests/report_test.sh, in the sweep runner's schema.

Usage: make_sweep.py OUT [--perturb] [--ensemble trend|none]

The numbers follow the paper's laws with parameters deliberately unlike the paper's, so that a report that printed
the paper's values instead of fitting would fail the test:
  Eq. 7   F_max = a v^alpha + W*                     soft: a = 3.0, alpha = 1.45, W* = 6.0 N (fig9)
                                                     stiff: a = 9.0, alpha = 1.30, W* = 5.8 N (fig11)
  Eq. 17  F_max = a v^alpha (1 - exp(-mu_eff K~ h)) + W*, muK = 1.5, dx0 = 20 m, zeta = 95 (table1, Eq. 13)
  Eq. 9   dx = dx0 exp(-zeta eta M_w)                (table1, 3 % multiplicative noise)
  fig12   a(r_p) = a (r_p / 5 mm)^(1.5 alpha) (Eq. 16: a ~ (rho_p V_p)^(beta/(1+beta))), alpha the same for every r_p
Noise is Gaussian with a fixed seed: 0.15 N on fig9, 0.3 N on fig11, 0.5 % of F_max - W* on fig12 (five speeds per
radius, so that each radius gets a free three-parameter fit). table1 gets 0.05 N of noise and is
then sorted so that F_max falls strictly with M_w at each v0 (the monotonic check must PASS); --perturb raises
F_max of M_w = 0.5819 kg at v0 = 10 m/s by 15 %, which makes exactly one adjacent pair violate it (FAIL).
table1 runs get a short impact.log (301 rows) whose maximum is F_max at t_contact + t_peak, and a summary.json; the
reference run (3.4914 kg, 10 m/s) also gets impact.data (the 13-particle xballs file next to this script). One
failed row is included (it must be skipped and listed).

--ensemble adds the ensemble sweep's 144 rows (drivers/sweep.py ensemble: the 8 masses ENSEMBLE_MASSES, fills
1-3, impact points y = 0, -5, +5 mm, v0 = 10 and 5 m/s; results.csv rows only, no run folders), nested as the real
runs are:
  F_max = F0 + slope M_w + fill + release + point
with F0 = 150 / 60 N at v0 = 10 / 5 m/s, slope ENSEMBLE_SLOPE (trend: 6 and 3 N/kg; none: 0), and Gaussian terms of
sd 4 / 2 N per fill (the same at every mass), 3 / 1.5 N per release (fill and mass) and 5 / 2.5 N per point, from
their own fixed seed (the other sweeps' numbers do not change).
"""
import json
import math
import os
import random
import shutil
import sys

X0, Y0, AREA, ETA, MREF, G = 0.1, 0.16, 0.01, 0.21, 3.49, 9.8
SOFT = dict(a=3.0, alpha=1.45, wstar=6.0)
STIFF = dict(a=9.0, alpha=1.30, wstar=5.8)
MUK, DX0, ZETA = 1.5, 20.0, 95.0
MASSES = [3.4914, 1.3966, 0.5819, 0.3491, 0.3025, 0.2606]
ENSEMBLE_MASSES = [3.4914, 2.0948, 1.3966, 1.0474, 0.931, 0.8146, 0.4655, 0.2606]
ENSEMBLE_OFFSETS = [0.0, -0.005, 0.005]
# v0: (F0 [N], slope [N/kg] of the trend, sd per fill, per release, per point [N])
ENSEMBLE = {10.0: (150.0, 6.0, 4.0, 3.0, 5.0), 5.0: (60.0, 3.0, 2.0, 1.5, 2.5)}
V0S = [10.0, 10.0 / math.sqrt(4)]
FALL = 0.1045  # free fall from h0 = 0.2 m to the bed's surface [m]
HEADER = ("sweep,run,status,wall_mass_kg,v0_mps,h0_m,projectile_radius_m,stiffness_Npm,v_impact_mps,W_star_N,"
          "F_max_N,t_peak_s,dx_max_m,max_overlap_ratio,energy_error,wall_s,dir,fill_seed,offset_y_m")
DT, T_END, T_PLACE, T_CONTACT, T_PEAK = 2e-5, 0.006, 0.001, 0.0012, 0.0006


def h(m):
    x = X0 + DX0 * math.exp(-ZETA * ETA * m)
    return 2 * AREA * (x + Y0) / (x * x * Y0)


def k_tilde(hh):
    return MUK / (1 - math.exp(-MUK * hh)) - 1 / hh


def janssen_dynamic(m):
    mu_eff = MUK / k_tilde(h(MREF))
    hh = h(m)
    return 1 - math.exp(-mu_eff * k_tilde(hh) * hh)


def v_impact(v0):
    return math.sqrt(v0 * v0 + 2 * G * FALL)


def eq7(v, p, a=None):
    return (p["a"] if a is None else a) * v ** p["alpha"] + p["wstar"]


def write_log(path, fmax, wstar, dx_max, vimp):
    """F_base(t): rest at W*, a Gaussian rise to F_max at t_contact + t_peak, a dip ("levitation"), recovery."""
    rows = []
    n = int(round(T_END / DT))
    for i in range(n + 1):
        t = i * DT
        tau = t - T_CONTACT
        if tau < 0:
            f, xw = wstar, X0
        else:
            g1 = math.exp(-((tau - T_PEAK) / 0.00025) ** 2)
            dip = math.sin(math.pi * (tau - T_PEAK) / 0.002) ** 2 if T_PEAK < tau < T_PEAK + 0.002 else 0.0
            ripple = 0.02 * math.sin(2 * math.pi * tau / 0.0004) if tau > T_PEAK + 0.002 else 0.0
            f = wstar * (1 - 0.9 * dip + ripple) + (fmax - wstar) * g1
            xw = X0 + dx_max * (1 - math.exp(-tau / 0.0005))
        if i == int(round((T_CONTACT + T_PEAK) / DT)):
            f = fmax  # the sampled maximum is exactly the table's F_max
        if t < T_PLACE - 1e-12:
            zp = vz = "nan"
        else:
            zp = "%.9g" % (0.0955 + 0.005 - vimp * (t - T_PLACE) if tau < 0 else 0.1 - vimp * T_CONTACT)
            vz = "%.9g" % (-vimp if tau < T_PEAK else -0.2 * vimp)
        rows.append("%14.9g %14.9g %14.9g %14.9g %14.9g %14s %14s" % (t, f, f, xw, 0.0, zp, vz))
    with open(path, "w") as fh:
        fh.write("# impact (synthetic, tests/data/report/make_sweep.py); time from the start of this run\n")
        fh.write("%14s %14s %14s %14s %14s %14s %14s\n" % ("time", "F_base", "F_base_clipped", "x_wall", "v_wall",
                                                          "z_p", "vz_p"))
        fh.write("\n".join(rows) + "\n")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    perturb = "--perturb" in sys.argv[2:]
    ensemble = None
    if "--ensemble" in sys.argv[2:]:
        ensemble = sys.argv[sys.argv.index("--ensemble") + 1:][:1]
        if ensemble not in (["trend"], ["none"]):
            sys.exit("make_sweep.py: --ensemble takes trend or none")
        ensemble = ensemble[0]
    here = os.path.dirname(os.path.abspath(__file__))
    rnd = random.Random(20240613)
    if os.path.exists(out):
        shutil.rmtree(out)
    os.makedirs(out)
    lines = [HEADER]

    def add(sweep, run, m, v0, rp, k, vimp, fmax, dx, status="done", wstar=None):
        d = os.path.join(sweep, run)
        os.makedirs(os.path.join(out, d), exist_ok=True)
        ws = SOFT["wstar"] if wstar is None else wstar
        if status == "done":
            summary = dict(W_star_N=ws, F_max_N=fmax, t_peak_s=T_PEAK, t_contact_s=T_CONTACT, v_impact_mps=vimp,
                           dx_max_m=dx, wall_mass_kg=m, input_v0=v0, input_stiffness=k, input_projectile_radius=rp)
            with open(os.path.join(out, d, "summary.json"), "w") as fh:
                json.dump(summary, fh, indent=2)
        num = lambda x: "" if x is None else "%.10g" % x
        lines.append(",".join([sweep, run, status, num(m), num(v0), "0.2", num(rp), num(k),
                               num(vimp if status == "done" else None), num(ws if status == "done" else None),
                               num(fmax), num(T_PEAK if status == "done" else None), num(dx), "0.05", "1e-4",
                               "0.5", d, "", ""]))
        return d

    # table1: masses x v0, F_max strictly falling with M_w at each v0
    for v0 in V0S:
        vimp = v_impact(v0)
        vals = [eq7(vimp, SOFT, a=SOFT["a"] * janssen_dynamic(m)) + rnd.gauss(0, 0.05) for m in MASSES]
        vals.sort(reverse=True)  # MASSES are in falling order
        for m, fmax in zip(MASSES, vals):
            if perturb and abs(m - 0.5819) < 1e-9 and v0 == 10.0:
                fmax *= 1.15
            dx = DX0 * math.exp(-ZETA * ETA * m) * (1 + rnd.gauss(0, 0.03))
            run = "M%.4f_v%.4f" % (m, v0)
            d = add("table1", run, m, v0, 0.005, 1.2e5, vimp, fmax, dx)
            write_log(os.path.join(out, d, "impact.log"), fmax, SOFT["wstar"], dx, vimp)
            if abs(m - 3.4914) < 1e-9 and v0 == 10.0:
                shutil.copy(os.path.join(here, "impact.data"), os.path.join(out, d, "impact.data"))

    # fig9 / fig11: the static wall over a range of impact speeds
    v0_range = [0, 1, 2, 3, 4.5, 6, 8, 10, 12.5, 15]
    for sweep, p, k, noise in (("fig9", SOFT, 1.2e5, 0.15), ("fig11", STIFF, 1.2e6, 0.3)):
        for v0 in v0_range:
            vimp = v_impact(v0)
            add(sweep, "v%.4f" % v0, 3.4914, v0, 0.005, k, vimp, eq7(vimp, p) + rnd.gauss(0, noise), 1e-6,
                wstar=p["wstar"])
    add("fig9", "v20.0000", 3.4914, 20.0, 0.005, 1.2e5, None, None, None, status="failed")

    # fig12: projectile radius 5-40 mm at five v0, alpha independent of r_p
    for rp in (0.005, 0.01, 0.02, 0.04):
        a_r = SOFT["a"] * (rp / 0.005) ** (1.5 * SOFT["alpha"])
        for v0 in (2.0, 4.0, 6.0, 8.0, 10.0):
            vimp = v_impact(v0)
            f = eq7(vimp, SOFT, a=a_r)
            f = SOFT["wstar"] + (f - SOFT["wstar"]) * (1 + rnd.gauss(0, 0.005))
            add("fig12", "r%.3f_v%.4f" % (rp, v0), 3.4914, v0, rp, 1.2e5, vimp, f, 1e-6)

    if ensemble:
        ens = random.Random(20240614)
        for v0, (f0, slope, sd_fill, sd_release, sd_point) in ENSEMBLE.items():
            slope = slope if ensemble == "trend" else 0.0
            vimp = v_impact(v0)
            for seed in (1, 2, 3):
                fill = ens.gauss(0, sd_fill)
                for m in ENSEMBLE_MASSES:
                    release = ens.gauss(0, sd_release)
                    for dy in ENSEMBLE_OFFSETS:
                        f = f0 + slope * m + fill + release + ens.gauss(0, sd_point)
                        run = "seed%d/M%g-v%.4g-y%+gmm" % (seed, m, v0, dy * 1e3)
                        lines.append(",".join(["ensemble", run, "done", "%g" % m, "%g" % v0, "0.2", "0.005", "1.2e+05",
                                               "%.10g" % vimp, "9.4", "%.10g" % f, "0.0012", "1e-5", "0.05", "1e-4",
                                               "0.5", "ensemble/" + run, str(seed), "%g" % dy]))

    with open(os.path.join(out, "results.csv"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("make_sweep: wrote %d rows to %s%s%s" % (len(lines) - 1, os.path.join(out, "results.csv"),
                                                   " (perturbed)" if perturb else "",
                                                   " (ensemble: %s)" % ensemble if ensemble else ""))


if __name__ == "__main__":
    main()
