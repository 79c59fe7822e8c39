#!/usr/bin/python3
"""Crack-growth onset against linear elastic fracture mechanics, and its dependence on where the
crack tip sits in the lattice (docs/verification.md, "Fracture onset against LEFM").

usage: tools/lefm_onset.py [--pdshell build/app/pdshell] [--n 60] [--cases centre,edge]
                           [--fracs 0,0.2,0.4,0.6,0.8] [--formulation corrected] [--md FILE]

A strip W = 1 m wide and 3 m tall (h = 0.01 m, E = 200 GPa, nu = 0.3, Gc = 1000 J/m^2), N x 3N
points, in-plane only (uz, rx, ry fixed everywhere), held by a statically determinate set of
supports (ux, uy at the bottom centre, uy at the bottom right: the reactions of the
self-equilibrated loads are zero) and loaded by a uniform traction sigma on the top and bottom
edges (force control), quasi-static with 100 load steps from 0.8 to 1.3 sigma_c:

  centre  a centre crack 2a, a near 0.2 m (2a/W = 0.4): Tada's F = (1 - 0.025 l^2 + 0.06 l^4)
          sqrt(sec(pi l / 2)), l = 2a/W;
  edge    an edge crack a near 0.3 m (a/W = 0.3): Tada's (Brown-Srawley) F = 1.12 - 0.231 r
          + 10.55 r^2 - 21.72 r^3 + 30.39 r^4, r = a/W (the ends free to rotate);

sigma_c = sqrt(E Gc / (pi a)) / F (plane stress). The tip is put at a fraction `frac` of a
spacing past the middle between two point columns (a = (k + frac) dx for the edge crack; each
tip of the centre crack likewise), for each --fracs. The onset is the load step at which the
first bond beyond the initial crack breaks: reported as the bracket [last step without, first
step with growth] / sigma_c. The strip's elastic energy release rate is checked separately (a
compliance check over a in [0.25, 0.35] agrees with Tada's within 2 %), so the spread over
`frac` is the bond-breaking criterion's, not the elastic solution's. Needs /usr/bin/python3.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
E, NU, GC, W, H, HT = 200e9, 0.3, 1000.0, 1.0, 3.0, 0.01
SIGMA0 = 1.0e7  # traction at load factor 1 [Pa]

CASE = """name: lefm_onset
material: {{E: {E}, nu: {nu}, Gc: {Gc}}}
model: {{formulation: {formulation}}}
shell:
  geometry: {{type: plate, length: {W}, width: {H}, nx: {nx}, ny: {ny}}}
  thickness: {h}
cracks:
{cracks}
constraints:
  - {{set: all, dofs: [uz, rx, ry]}}
  - {{at: [{xc}, 0, 0], dofs: [ux, uy]}}
  - {{at: [{W}, 0, 0], dofs: [uy]}}
loads:
  - {{type: edge_load, edge: top, force_per_length: [0, {p}, 0]}}
  - {{type: edge_load, edge: bottom, force_per_length: [0, {mp}, 0]}}
solver: {{type: quasi_static, steps: 100, history: [[0, 0], [1, {f0}], [2, {f1}]]}}
output: {{plots: false, vtu: false}}
"""


def tada(case, a):
    if case == "edge":
        r = a / W
        return 1.12 - 0.231 * r + 10.55 * r**2 - 21.72 * r**3 + 30.39 * r**4
    lam = 2 * a / W
    return (1 - 0.025 * lam**2 + 0.06 * lam**4) * math.sqrt(1 / math.cos(math.pi * lam / 2))


def geometry(case, n, frac):
    """Crack length a and the crack segments for a tip `frac` of a spacing past a mid-column."""
    dx = W / n
    y = H / 2  # between two point rows (3N rows)
    if case == "edge":
        a = (round(0.3 / dx) + frac) * dx
        return a, [(-0.05, y, a, y)]
    a = (round(0.2 / dx) + frac) * dx  # the tips at 0.5 ± a: 0.5 is a mid-column for even N
    return a, [(0.5 - a, y, 0.5 + a, y)]


def onset(pdshell, case, n, frac, formulation, work):
    a, segs = geometry(case, n, frac)
    sc = math.sqrt(E * GC / (math.pi * a)) / tada(case, a)
    cracks = "\n".join(f"  - {{from: [{x0:.10g}, {y0:.10g}, 0], to: [{x1:.10g}, {y1:.10g}, 0]}}"
                       for x0, y0, x1, y1 in segs)
    p = SIGMA0 * HT
    text = CASE.format(E=E, nu=NU, Gc=GC, formulation=formulation, W=W, H=H, nx=n, ny=3 * n,
                       h=HT, cracks=cracks, xc=W / 2, p=p, mp=-p, f0=0.8 * sc / SIGMA0,
                       f1=1.3 * sc / SIGMA0)
    tag = f"{case}_{n}_{frac:g}_{formulation}"
    path = os.path.join(work, tag + ".yaml")
    with open(path, "w") as f:
        f.write(text)
    out = os.path.join(work, tag)
    r = subprocess.run([pdshell, "run", path, "-o", out], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{tag}: pdshell failed:\n{r.stderr[-2000:]}")
    before = first = None
    with open(os.path.join(out, "history.csv")) as f:
        for row in csv.DictReader(f):
            if row["equilibrium"] != "1":
                continue
            s = float(row["factor"]) * SIGMA0
            if first is None and float(row["crack_extension"]) > 0:
                first = s
            if first is None:
                before = s
    return a, before / sc, (first / sc if first else float("nan"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pdshell", default=os.path.join(ROOT, "build", "app", "pdshell"))
    ap.add_argument("--n", type=int, default=60)
    ap.add_argument("--cases", default="centre,edge")
    ap.add_argument("--fracs", default="0,0.2,0.4,0.6,0.8")
    ap.add_argument("--formulation", default="corrected")
    ap.add_argument("--md")
    ap.add_argument("--work")
    a = ap.parse_args()
    fracs = [float(v) for v in a.fracs.split(",")]
    work = a.work or tempfile.mkdtemp(prefix="pdshell_lefm_")
    os.makedirs(work, exist_ok=True)
    lines = [f"N = {a.n} (Δx = {W / a.n:.4g} m, δ = 3.015 Δx), formulation `{a.formulation}`; "
             "onset bracket / σc(LEFM) per tip position (fraction of a spacing past the middle "
             "between two point columns):", "",
             "| case | " + " | ".join(f"frac {f:g}" for f in fracs) + " | mean | spread |",
             "|---|" + "---|" * (len(fracs) + 2)]
    for case in a.cases.split(","):
        cells, mids = [], []
        for fr in fracs:
            length, lo, hi = onset(a.pdshell, case, a.n, fr, a.formulation, work)
            print(f"{case} N={a.n} frac={fr:g} a={length:.5g}: onset {lo:.3f}-{hi:.3f} σc",
                  file=sys.stderr, flush=True)
            cells.append(f"{lo:.3f}–{hi:.3f}")
            mids.append(0.5 * (lo + hi))
        mean = sum(mids) / len(mids)
        lines.append(f"| {case} | " + " | ".join(cells) +
                     f" | {mean:.3f} | {min(mids):.3f}–{max(mids):.3f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if a.md:
        with open(a.md, "w") as f:
            f.write(text)


if __name__ == "__main__":
    sys.exit(main())
