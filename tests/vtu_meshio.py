#!/usr/bin/python3
"""vtu_meshio.py PDSHELL WORKDIR: result.vtu and a quasi-static series read by meshio, a reader
independent of pdshell (Debian python3-meshio). Checks the surface cells, the point data against
points.csv, the area array and the PVD frame values (the load factors of history.csv). Exits 77
(skipped) when meshio is not installed."""
import csv
import math
import os
import re
import subprocess
import sys

try:
    import meshio
except ImportError:
    print("SKIP: meshio is not installed (Debian: apt-get install python3-meshio)")
    sys.exit(77)

exe, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
fails = []


def check(ok, what):
    print(("ok   " if ok else "FAIL: ") + what)
    if not ok:
        fails.append(what)


def run(case, out, *sets):
    path = os.path.join(work, out + ".yaml")
    with open(path, "w") as f:
        f.write(case)
    args = [exe, "run", path, "-o", os.path.join(work, out)]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, stderr=subprocess.DEVNULL,
                   env=dict(os.environ, OMP_NUM_THREADS="1"))
    return os.path.join(work, out)


# A plate with a clamped (fictitious-layer) edge: 8 x 6 real points, 7 x 5 quads between them.
plate = """material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 0.4, width: 0.3, nx: 8, ny: 6}
  thickness: 0.01
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [1.0e5, 0.0, -1.0e4]}
solver: {type: implicit}
output: {plots: false}
"""
d = run(plate, "plate")
m = meshio.read(os.path.join(d, "result.vtu"))
rows = list(csv.DictReader(open(os.path.join(d, "points.csv"))))
check(len(m.points) == 48 == len(rows), f"48 points (read {len(m.points)}, csv {len(rows)})")
blocks = [(c.type, len(c.data)) for c in m.cells]
check(blocks == [("quad", 35)], f"35 quads and nothing else (read {blocks})")
quads = m.cells[0].data
check(quads.min() >= 0 and quads.max() < 48 and all(len(set(q)) == 4 for q in quads),
      "every quad joins 4 distinct written points")
names = ["displacement", "rotation", "damage", "thickness", "temperature", "normal", "area",
         "tangent", "membrane_force", "bending_moment", "shear_force", "von_mises_top",
         "von_mises_bottom", "part", "joint"]
check(sorted(m.point_data) == sorted(names), f"point arrays {sorted(m.point_data)}")
area = m.point_data["area"].ravel()
check(math.isclose(area.sum(), 0.12, rel_tol=1e-12), f"areas add up to the plate's 0.12 m² "
      f"({area.sum():.15g})")
u, x = m.point_data["displacement"], m.points
worst = 0.0
for i, r in enumerate(rows):
    for a, c in enumerate(("x", "y", "z")):
        worst = max(worst, abs(x[i][a] - float(r[c])))
    for a, c in enumerate(("ux", "uy", "uz")):
        worst = max(worst, abs(u[i][a] - float(r[c])) / max(1e-30, abs(u).max()))
check(worst < 1e-11, f"points and displacements agree with points.csv (12 digits; {worst:.1e})")
Nv, Mv = m.point_data["membrane_force"], m.point_data["bending_moment"]
worst = 0.0
for i, r in enumerate(rows):
    for a, c in enumerate(("N11", "N22", "N12")):
        worst = max(worst, abs(Nv[i][a] - float(r[c])) / max(1e-30, abs(Nv).max()))
    for a, c in enumerate(("M11", "M22", "M12")):
        worst = max(worst, abs(Mv[i][a] - float(r[c])) / max(1e-30, abs(Mv).max()))
check(worst < 1e-11, f"the resultants agree with points.csv (12 digits; {worst:.1e})")

# A quasi-static series: frame value = load factor (history.csv), names step_%08d.vtu.
qs = """material: {E: 200.0e9, nu: 0.3, Gc: 1000.0}
shell:
  geometry: {type: plate, length: 1.0, width: 1.5, nx: 10, ny: 15}
  thickness: 0.01
constraints:
  - {set: all, dofs: [uz, rx, ry]}
  - {set: bottom, dofs: [uy]}
  - {set: top, dofs: [uy], value: 2.0e-4}
  - {at: [0.5, 0, 0], dofs: [ux]}
solver: {type: quasi_static, steps: 3, history: [[0, 0], [1, 0.7], [2, 1.3]]}
output: {plots: false}
"""
d = run(qs, "qs")
hist = list(csv.DictReader(open(os.path.join(d, "history.csv"))))
pvd = open(os.path.join(d, "result.pvd")).read()
frames = re.findall(r'timestep="([^"]+)" group="" part="0" file="([^"]+)"', pvd)
check([f for _, f in frames] == [f"series/step_{int(r['step']):08d}.vtu" for r in hist],
      f"one frame per step, 8-digit names ({[f for _, f in frames]})")
check(all(math.isclose(float(t), float(r["factor"]), rel_tol=1e-11) for (t, _), r in
          zip(frames, hist)), f"frame values are the load factors ({[t for t, _ in frames]})")
for _, f in frames:
    fm = meshio.read(os.path.join(d, f))
    check([(c.type, len(c.data)) for c in fm.cells] == [("quad", 9 * 14)] and
          len(fm.points) == 150, f"{f}: 150 points, 126 quads")
sys.exit(1 if fails else 0)
