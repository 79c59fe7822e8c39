#!/usr/bin/python3
r"""Independent CalculiX (ccx) reference for the heated plate (examples/01_flat_shell/heated.yaml).

Square plate x in [0, 1], y in [0, 1] m in the x-y plane, thickness h = 0.1 m, E = 200e9 Pa,
nu = 0.3, thermal expansion alpha = 1.2e-5 1/K, linear static; x = 0 clamped (DOFs 1-6 on the
shell nodes, as in flat_shell_ccx.py), free elsewhere, no mechanical load.  Temperature change
    dT(x, y) = T0 + Tx x + Ty y   (default 100 y K),
uniform through the thickness: *INITIAL CONDITIONS, TYPE=TEMPERATURE 0 on every node, then a
*TEMPERATURE per shell node in the step (ccx applies it to the expanded fibre nodes; the script
checks the expanded nodes' NT against dT).  A membrane problem: uz and the bending rotations
come out ~0 (printed relative to max|u|).

Mesh and extraction are flat_shell_ccx.py's (imported): structured S8R, the output grid
k/nel split --refine times plus --grade geometric levels (ratio 1/2) at the clamp x = 0;
u = the middle fibre node, ry = (ux_top - ux_bot)/h, rx = -(uy_top - uy_bot)/h,
rz = 1/2 (d uy/dx - d ux/dy) by finite differences on the output grid.
Output CSV (--out): the flat references' format, header x,y,ux,uy,uz,rx,ry,rz on the
(nel+1)^2 regular grid, sorted by y then x.

Committed reference (tools/fea/README.md, "Heated plate"):
    /usr/bin/python3 tools/fea/heated_plate_ccx.py --nel 80 --refine 2 \
        --out tests/reference/heated_plate_ccx.csv
Mesh study (entries NEL[rREFINE][gGRADE]; field differences against the last entry):
    /usr/bin/python3 tools/fea/heated_plate_ccx.py --convergence 20,40,80,40g0,40g5,80r2
"""

import argparse
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import flat_shell_ccx as fs  # noqa: E402

E_DEFAULT = 200e9
NU_DEFAULT = 0.3
ALPHA_DEFAULT = 1.2e-5
H_DEFAULT = 0.1


def temperature(x, y, T0, Tx, Ty):
    return T0 + Tx * x + Ty * y


def write_deck(path, mesh, h, E, nu, alpha, T, material="iso"):
    """T(x, y): the temperature change at a shell node."""
    out = ["** heated_plate_ccx.py: clamped square plate, in-plane temperature gradient, S8R",
           f"** L={mesh.L} W={mesh.W} h={h} E={E} nu={nu} alpha={alpha} nel={mesh.nx}x{mesh.ny}"]
    out.extend(fs.plate_mesh_lines(mesh))
    out.append("*MATERIAL, NAME=MAT")
    out.extend(common.material_lines(E, nu, material))
    out.append("*EXPANSION")
    out.append(f"{alpha:.15g}")
    out.append("*SHELL SECTION, ELSET=EALL, MATERIAL=MAT")
    out.append(f"{h:.15g}")
    out.append("*INITIAL CONDITIONS, TYPE=TEMPERATURE")
    out.append("NALL, 0.0")
    out.append("*STEP")
    out.append("*STATIC")
    # the flat tool's clamp (see flat_shell_ccx.write_deck): DOFs 1-3 alone are a hinge
    out.append("*BOUNDARY")
    out.append("LEFT, 1, 6, 0.0")
    # one value per shell node, no gradient field: uniform through the thickness
    out.append("*TEMPERATURE")
    for n, i, j in mesh.nodes():
        out.append(f"{n}, {T(*mesh.xy(i, j)):.12g}")
    out.append("*NODE OUTPUT, OUTPUT=3D")
    out.append("U, NT")
    out.append("*NODE PRINT, NSET=LEFT, TOTALS=ONLY")
    out.append("RF")
    out.append("*END STEP")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def solve(nel, workdir, h=H_DEFAULT, E=E_DEFAULT, nu=NU_DEFAULT, alpha=ALPHA_DEFAULT,
          T0=0.0, Tx=0.0, Ty=100.0, refine=1, grade=fs.GRADE_DEFAULT, ratio=0.5,
          material="iso", ccx="ccx"):
    xc = common.graded_axis(nel * refine, 1.0, grade, 0, ratio)
    yc = common.graded_axis(nel * refine, 1.0, 0, 0, ratio)
    mesh = fs.Mesh(xc, yc)
    T = lambda x, y: temperature(x, y, T0, Tx, Ty)
    job = "heated_plate"
    write_deck(os.path.join(workdir, job + ".inp"), mesh, h, E, nu, alpha, T, material)
    dt = common.run_ccx(workdir, job, ccx)
    coords, blocks = common.read_frd_blocks(os.path.join(workdir, job + ".frd"))
    U, rx, ry, rz, diag, Ut, Ub = fs.extract_fields(mesh, h, coords, blocks["DISP"])
    # the temperatures ccx used at the expanded nodes
    nt = blocks.get("NDTEMP", {})
    dev = max((abs(v[0] - T(*coords[n][:2])) for n, v in nt.items()), default=float("nan"))
    diag["expanded nodes: max|NT - dT(x, y)| [K]"] = dev
    diag["expanded nodes with NT"] = len(nt)
    rf = common.read_rf_totals(os.path.join(workdir, job + ".dat"))
    gx = [int(np.argmin(np.abs(xc - k / nel))) for k in range(nel + 1)]
    gy = [int(np.argmin(np.abs(yc - k / nel))) for k in range(nel + 1)]
    assert np.allclose(xc[gx], np.arange(nel + 1) / nel, atol=1e-12)
    assert np.allclose(yc[gy], np.arange(nel + 1) / nel, atol=1e-12)
    sub = np.ix_(gy, gx)
    g = np.arange(nel + 1) / nel
    rz_out = fs.drilling_rotation(U[sub], g, g)
    diag["output grid: max|u_mid-(u_top+u_bot)/2| (x,y,z)"] = \
        np.abs(U[sub] - 0.5 * (Ut[sub] + Ub[sub])).max(axis=(0, 1))
    return dict(mesh=mesh, nel=nel, U=U[sub], rx=rx[sub], ry=ry[sub], rz=rz_out, diag=diag,
                rf=rf, time=dt, nx_fe=mesh.nx, ny_fe=mesh.ny, alpha=alpha, T0=T0, Tx=Tx, Ty=Ty)


def stack(res):
    return np.concatenate([res["U"], res["rx"][..., None], res["ry"][..., None],
                           res["rz"][..., None]], axis=-1)


def report(res):
    n = res["nel"]
    U = res["U"]
    print(f"output grid nel={n}, FE mesh {res['nx_fe']}x{res['ny_fe']} S8R, ccx time {res['time']:.1f} s")
    for y in (0.0, 0.5, 1.0):
        b = int(round(y * n))
        print(f"  (x=1, y={y:g}): ux = {U[b, -1, 0]:.7e}  uy = {U[b, -1, 1]:.7e}  "
              f"uz = {U[b, -1, 2]:.3e}  rz = {res['rz'][b, -1]:.7e}")
    umax = np.abs(U[..., :2]).max()
    print(f"  membrane check: max|ux, uy| = {umax:.4e}; max|uz| = {np.abs(U[..., 2]).max():.3e} "
          f"({np.abs(U[..., 2]).max() / umax:.1e} of it); max|rx|, max|ry| = "
          f"{np.abs(res['rx']).max():.3e}, {np.abs(res['ry']).max():.3e} rad (x 1 m: "
          f"{max(np.abs(res['rx']).max(), np.abs(res['ry']).max()) / umax:.1e} of max|u|)")
    # far from the clamp the plate expands freely (a linear dT is compatible): the strain
    # there is alpha dT, i.e. d ux/dx = d uy/dy = alpha (T0 + Tx x + Ty y)
    g = np.arange(n + 1) / n
    X, Y = np.meshgrid(g, g)
    exx = np.gradient(U[..., 0], g, axis=1, edge_order=2)
    eyy = np.gradient(U[..., 1], g, axis=0, edge_order=2)
    free = res["alpha"] * temperature(X, Y, res["T0"], res["Tx"], res["Ty"])
    far = X >= 0.9 - 1e-12
    print(f"  strain at x >= 0.9 against the free expansion alpha dT: max|exx - a dT| = "
          f"{np.abs(exx - free)[far].max():.3e}, max|eyy - a dT| = {np.abs(eyy - free)[far].max():.3e}"
          f" (max a dT = {np.abs(free).max():.3e})")
    print(f"  reaction total at x=0: {res['rf']} (no load: should be ~0)")
    for k, v in res["diag"].items():
        print(f"  {k}: {v}")


def parse_entry(s):
    m = re.fullmatch(r"(\d+)(?:r(\d+))?(?:g(\d+))?", s.strip())
    if not m:
        raise SystemExit(f"bad --convergence entry {s!r}: NEL[rREFINE][gGRADE]")
    return int(m.group(1)), int(m.group(2) or 1), (int(m.group(3)) if m.group(3) else None)


def convergence(a, base):
    names = ["ux", "uy", "uz", "rx", "ry", "rz"]
    entries = [parse_entry(s) for s in a.convergence.split(",")]
    rows, fields = [], []
    for nel, refine, grade in entries:
        grade = a.grade if grade is None else grade
        wd = os.path.join(base, f"n{nel}r{refine}g{grade}")
        os.makedirs(wd, exist_ok=True)
        res = solve(nel, wd, a.h, a.E, a.nu, a.alpha, a.T0, a.Tx, a.Ty, refine, grade,
                    a.ratio, a.material, a.ccx)
        U = res["U"]
        tipv = (U[nel, -1, 0], U[nel, -1, 1], U[nel // 2, -1, 1])
        rows.append((f"{nel}r{refine}g{grade}", res["nx_fe"], res["ny_fe"], tipv, res["time"]))
        fields.append((nel, stack(res)))
        print(f"{nel}r{refine}g{grade}: FE {res['nx_fe']}x{res['ny_fe']}  ux(1,1) = {tipv[0]:.7e}  "
              f"uy(1,1) = {tipv[1]:.7e}  uy(1,0.5) = {tipv[2]:.7e}  ({res['time']:.1f} s)", flush=True)
    ref = rows[-1]
    print("\n| entry | FE mesh | ux(1,1) | uy(1,1) | uy(1,0.5) | d ux(1,1) | d uy(1,1) | d uy(1,0.5) |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]}x{r[2]} | {r[3][0]:.7e} | {r[3][1]:.7e} | {r[3][2]:.7e} | " +
              " | ".join(f"{(r[3][k] / ref[3][k] - 1) * 100:+.4f}%" for k in range(3)) + " |")
    n0 = min(n for n, _ in fields)
    nref, fref = fields[-1]
    fr = fref[::nref // n0, ::nref // n0]
    g = np.arange(n0 + 1) / n0
    keep = g >= 0.1 - 1e-12
    print(f"\nfield differences against {ref[0]} on the {n0}x{n0} grid: rel L2 (whole plate) | "
          "max|diff|/max|ref| (whole plate) | max|diff|/max|ref| (x >= 0.1); uz, rx, ry are ~0 "
          "(membrane) and shown against max|ux, uy|, resp. that / 1 m")
    scale = np.abs(fr[..., :2]).max()
    print("| entry | " + " | ".join(names) + " |")
    print("|---" * (len(names) + 1) + "|")
    for (nel, f), r in zip(fields[:-1], rows[:-1]):
        if nel % n0 or nref % n0:
            continue
        fc = f[::nel // n0, ::nel // n0]
        cells = []
        for k in range(6):
            d = fc[..., k] - fr[..., k]
            den = np.abs(fr[..., k]).max() if k in (0, 1, 5) else scale
            l2 = np.linalg.norm(d) / (np.linalg.norm(fr[..., k]) if k in (0, 1, 5) else
                                      np.linalg.norm(fr[..., :2]) / np.sqrt(2))
            cells.append(f"{l2:.1e} / {np.abs(d).max() / den:.1e} / {np.abs(d[:, keep]).max() / den:.1e}")
        print(f"| {r[0]} | " + " | ".join(cells) + " |")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--h", type=float, default=H_DEFAULT, help="thickness [m] (0.1)")
    p.add_argument("--E", type=float, default=E_DEFAULT, help="Young's modulus (200e9)")
    p.add_argument("--nu", type=float, default=NU_DEFAULT, help="Poisson ratio (0.3)")
    p.add_argument("--alpha", type=float, default=ALPHA_DEFAULT, help="expansion coefficient (1.2e-5)")
    p.add_argument("--T0", type=float, default=0.0, help="dT = T0 + Tx x + Ty y [K]: T0 (0)")
    p.add_argument("--Tx", type=float, default=0.0, help="Tx [K/m] (0)")
    p.add_argument("--Ty", type=float, default=100.0, help="Ty [K/m] (100)")
    p.add_argument("--nel", type=int, default=80, help="output grid intervals per side (80)")
    p.add_argument("--refine", type=int, default=1, help="FE elements per output interval (1)")
    p.add_argument("--grade", type=int, default=fs.GRADE_DEFAULT,
                   help="geometric refinement levels towards the clamp x = 0 (%d)" % fs.GRADE_DEFAULT)
    p.add_argument("--ratio", type=float, default=0.5, help="grading ratio (0.5)")
    p.add_argument("--material", choices=("iso", "ps"), default="iso",
                   help="iso (the reference) or ps (plane stress about the normal; a cross-check)")
    p.add_argument("--out", help="CSV to write (x,y,ux,uy,uz,rx,ry,rz on the output grid)")
    common.add_work_args(p)
    p.add_argument("--convergence", help="mesh study, entries NEL[rREFINE][gGRADE] (no CSV)")
    a = p.parse_args(argv)
    with common.work_dir(a, "heated_plate_ccx_") as base:
        if a.convergence:
            convergence(a, base)
            return 0
        res = solve(a.nel, base, a.h, a.E, a.nu, a.alpha, a.T0, a.Tx, a.Ty, a.refine, a.grade,
                    a.ratio, a.material, a.ccx)
        report(res)
        if a.out:
            fs.write_csv(a.out, res)
            print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
