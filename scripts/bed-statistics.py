#!/usr/bin/env python3
"""One estimator of a settled bed's structure, for any bed this code reads: an 'x y z r' bed file or a restart.

Usage: python3 scripts/bed-statistics.py BED [BED ...]     (prints a Markdown table, one row per bed)
Columns: grains, grain volume over the container (0.1 x 0.16 x 0.1 m), the bulk packing fraction (centres counted in
the interior: 2 mean diameters from the side walls and the base, 3 below the surface), the surface (mean over
2d x 2d columns of the highest grain top) and the highest top, the fill height (grain volume / (bulk fraction x
footprint)) -- the definitions of analysis/BedStatistics.cc -- and the contact structure from the overlaps: the
coordination number Z (grain-grain contacts per grain, over the interior grains), the rattlers' share (interior
grains without a contact) and the mean and largest grain-grain overlap relative to the pair's mean radius.
"""
import math
import sys

import numpy as np
from scipy.spatial import cKDTree

X0, Y0, Z0 = 0.1, 0.16, 0.1


def read_bed(path):
    with open(path) as f:
        head = f.readline()
    pos, rad = [], []
    if head.startswith("dpm-impact-restart"):
        with open(path) as f:
            for line in f:
                if not line.startswith("BaseParticle"):
                    continue
                w = line.split()
                i = w.index("position")
                pos.append([float(w[i + 1]), float(w[i + 2]), float(w[i + 3])])
                rad.append(float(w[w.index("radius") + 1]))
    else:
        with open(path) as f:
            for line in f:
                if line.startswith("#") or not line.strip():
                    continue
                v = [float(x) for x in line.split()[:4]]
                pos.append(v[:3])
                rad.append(v[3])
    return np.array(pos), np.array(rad)


def statistics(x, r):
    vol = 4.0 / 3.0 * math.pi * r ** 3
    d = 2 * r.mean()
    nx, ny = max(1, int(X0 / (2 * d))), max(1, int(Y0 / (2 * d)))
    top = np.zeros((nx, ny))
    i = np.clip((x[:, 0] / X0 * nx).astype(int), 0, nx - 1)
    j = np.clip((x[:, 1] / Y0 * ny).astype(int), 0, ny - 1)
    np.maximum.at(top, (i, j), x[:, 2] + r)
    surface = top.mean()
    lo = np.array([2 * d, 2 * d, 2 * d])
    hi = np.array([X0 - 2 * d, Y0 - 2 * d, surface - 3 * d])
    inside = np.all((x >= lo) & (x < hi), axis=1)
    region = np.prod(hi - lo)
    phi_bulk = vol[inside].sum() / region
    # grain-grain contacts: pairs closer than the sum of their radii
    tree = cKDTree(x)
    pairs = tree.query_pairs(2 * r.max(), output_type="ndarray")
    dist = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
    overlap = r[pairs[:, 0]] + r[pairs[:, 1]] - dist
    touching = overlap > 0
    cp = pairs[touching]
    rel = overlap[touching] / (0.5 * (r[cp[:, 0]] + r[cp[:, 1]]))
    z = np.bincount(cp.ravel(), minlength=len(r))
    return {"grains": len(r), "phi_container": vol.sum() / (X0 * Y0 * Z0), "phi_bulk": phi_bulk,
            "surface": surface, "top": (x[:, 2] + r).max(), "fill_height": vol.sum() / (phi_bulk * X0 * Y0),
            "Z": z[inside].mean(), "rattlers": (z[inside] == 0).mean(), "overlap_mean": rel.mean(),
            "overlap_max": rel.max(), "interior": int(inside.sum())}


def main(paths):
    if not paths:
        raise SystemExit(__doc__)
    print("| bed | grains | phi container | phi bulk | surface [m] | top [m] | fill height [m] | interior grains "
          "| Z | rattlers | overlap mean / max [r] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for p in paths:
        s = statistics(*read_bed(p))
        print(f"| {p} | {s['grains']} | {s['phi_container']:.4f} | {s['phi_bulk']:.4f} | {s['surface']:.4f} "
              f"| {s['top']:.4f} | {s['fill_height']:.4f} | {s['interior']} | {s['Z']:.3f} | {s['rattlers']:.3f} "
              f"| {s['overlap_mean']:.2e} / {s['overlap_max']:.2e} |")


if __name__ == "__main__":
    main(sys.argv[1:])
