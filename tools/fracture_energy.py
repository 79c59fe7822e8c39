#!/usr/bin/python3
"""Energy balance of stable crack growth: the energy a crack dissipates per unit area against Gc
(docs/verification.md, "Fracture", (e)).

usage: tools/fracture_energy.py [--pdshell build/app/pdshell] [--dx 0.01] [--m 3.015 ...]
                                [--formulation corrected] [--check] [--work DIR]

A double cantilever beam grows its crack stably under displacement control, so every load step
ends in equilibrium and the energy books close without any fracture-mechanics formula: a strip
2 m x 0.4 m (h = 0.01 m, E = 200 GPa, nu = 0.3, Gc = 1000 J/m^2), in-plane only, a crack along
its middle from the left end to x = 0.5 m, the two arms' ends (x < 0.021 m, y > 0.3 m and
y < 0.1 m) pulled apart by uy = +-Delta, the right end held, a no-fail zone at x < 0.05 m. With
P the upper arm's reaction (that of the lower arm is -P):

  external work  W = sum over steps of (P_i + P_(i-1)) (Delta_i - Delta_(i-1))   (both arms)
  elastic energy U = P Delta                                                      (both arms)
  dissipated     D = W - U,  per unit crack area D / (h da)

with da from the broken bonds (Nc directed bonds per spacing of advance: checked against the
tip's position). Measured from the step where the crack has grown 3 spacings to the last.
--check exits 1 unless the crack grew stably by at least 5 spacings, each spacing of advance
broke Nc bonds (within 3 %), and D / (h da) >= 0.98 Gc (the broken bonds alone hold Gc).
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GC, HT, LENGTH, WIDTH, A0, DELTA = 1000.0, 0.01, 1.2, 0.4, 0.5, 1.0e-3

CASE = """name: dcb
material: {{E: 200.0e9, nu: 0.3, Gc: {Gc}}}
model: {{formulation: {formulation}, horizon_factor: {m}}}
shell:
  geometry: {{type: plate, length: {L}, width: {W}, nx: {nx}, ny: {ny}}}
  thickness: {h}
cracks:
  - {{from: [-0.05, {yc}, 0], to: [{a0}, {yc}, 0]}}
regions:
  - {{box: [[-1, -1, -1], [0.05, 1, 1]], breakable: false}}
constraints:
  - {{set: all, dofs: [uz, rx, ry]}}
  - {{box: [[-1, 0.3, -1], [0.021, 1, 1]], dofs: [uy], value: {d}}}
  - {{box: [[-1, -1, -1], [0.021, 0.1, 1]], dofs: [uy], value: -{d}}}
  - {{set: right, dofs: [ux, uy]}}
solver: {{type: quasi_static, steps: 40, history: [[0, 0], [1, 0.3], [2, 0.7]]}}
output: {{plots: false, vtu: false}}
"""


def crack_interaction_count(m):
    """Nc of src/model/damage.cpp: directed bonds across a crack segment of one spacing."""
    r = math.ceil(m) + 1
    count = 0.0
    for i1 in range(-r, 0):
        for j1 in range(-r, r):
            for i2 in range(0, r):
                for j2 in range(-r, r):
                    x1, y1, x2, y2 = i1 + 0.5, j1 + 0.5, i2 + 0.5, j2 + 0.5
                    if math.hypot(x2 - x1, y2 - y1) > m * (1 + 1e-9):
                        continue
                    yc = y1 + (0 - x1) / (x2 - x1) * (y2 - y1)
                    if abs(yc) < 0.5 - 1e-12:
                        count += 1
                    elif abs(abs(yc) - 0.5) <= 1e-12:
                        count += 0.5
    return 2 * count


def run(pdshell, dx, m, formulation, work):
    nx, ny = round(LENGTH / dx), round(WIDTH / dx)
    tag = f"dcb_{dx:g}_{m:g}_{formulation}"
    path = os.path.join(work, tag + ".yaml")
    with open(path, "w") as f:
        f.write(CASE.format(Gc=GC, formulation=formulation, m=m, L=LENGTH, W=WIDTH, nx=nx, ny=ny,
                            h=HT, yc=WIDTH / 2, a0=A0, d=DELTA))
    out = os.path.join(work, tag)
    r = subprocess.run([pdshell, "run", path, "-o", out], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{tag}: pdshell failed:\n{r.stderr[-2000:]}")
    rows = list(csv.DictReader(open(os.path.join(out, "history.csv"))))
    nc = crack_interaction_count(m)
    work_sum, f0, p0, books = 0.0, 0.0, 0.0, []
    b0 = int(rows[0]["broken_bonds"])
    for row in rows:
        if row["equilibrium"] != "1":
            raise RuntimeError(f"{tag}: step {row['step']} without equilibrium (unstable growth)")
        f, p = float(row["factor"]), float(row["constraints.1.Fy"])
        work_sum += (p + p0) * (f - f0) * DELTA
        books.append((int(row["broken_bonds"]) - b0, work_sum - p * f * DELTA,
                      float(row["tip_x"]) if row["tip_x"] != "nan" else None))
        f0, p0 = f, p
    start = next((i for i, b in enumerate(books) if b[0] >= 3 * nc), None)
    if start is None:
        raise RuntimeError(f"{tag}: the crack grew by less than 3 spacings")
    (b1, d1, t1), (b2, d2, t2) = books[start], books[-1]
    cells = (b2 - b1) / nc
    per_cell = (b2 - b1) / ((t2 - t1) / dx) if t1 is not None and t2 != t1 else float("nan")
    return {"dx": dx, "m": m, "nc": nc, "cells": cells, "bonds_per_cell": per_cell,
            "ratio": (d2 - d1) / (cells * dx * HT) / GC}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pdshell", default=os.path.join(ROOT, "build", "app", "pdshell"))
    ap.add_argument("--dx", type=float, default=0.01)
    ap.add_argument("--m", type=float, nargs="+", default=[3.015])
    ap.add_argument("--formulation", default="corrected")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--work")
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="pdshell_dcb_")
    os.makedirs(work, exist_ok=True)
    print("| Δx | m | Nc | stable growth | bonds broken per spacing of advance | "
          "dissipated per unit area / Gc |\n|---|---|---|---|---|---|")
    failed = []
    for m in a.m:
        r = run(a.pdshell, a.dx, m, a.formulation, work)
        print(f"| {r['dx']:g} m | {m:g} | {r['nc']:g} | {r['cells']:.1f} spacings | "
              f"{r['bonds_per_cell']:.1f} | {r['ratio']:.3f} |", flush=True)
        if r["cells"] < 5:
            failed.append(f"m = {m:g}: grew {r['cells']:.1f} spacings (< 5)")
        if not abs(r["bonds_per_cell"] / r["nc"] - 1) <= 0.03:
            failed.append(f"m = {m:g}: {r['bonds_per_cell']:.1f} bonds per spacing, Nc = {r['nc']:g}")
        if not r["ratio"] >= 0.98:
            failed.append(f"m = {m:g}: dissipated {r['ratio']:.3f} Gc per unit area (< 0.98)")
    if a.check and failed:
        print("FAILED " + "; ".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
