#!/usr/bin/python3
r"""3-D solid CalculiX (ccx) model of the flat-shell case (seed paper §7.1).

The same plate as `flat_shell_ccx.py` (square x, y in [0, 1] m, thickness h,
E = 200e9 Pa, nu = 0.45, linear static, x = 0 clamped, line load px, pz [N/m] on
x = 1), but meshed as a genuine 3-D solid: C3D20R (or C3D20) bricks with
`--layers` elements through the thickness, z in [-h/2, h/2].  Its purpose is to
measure how far the shell reference (`tests/reference/flat_shell_L*_ccx.csv`,
S8R = one layer of expanded C3D20R bricks with ccx's shell-type clamp and nodal
line load) is from the 3-D elasticity solution.

  * in-plane mesh: the output grid x, y = k/nel, split `--refine` times, plus the
    shell tool's geometric grading of the first x interval at the clamp
    (`--grade` levels, ratio `--ratio`), i.e. `flat_shell_ccx.graded_axis`;
  * clamp: every node on the face x = 0 (the whole thickness) fixed in x, y, z
    (a welded rigid wall; the shell model's clamp is a Mindlin-type fibre clamp);
  * load: the line load spread uniformly over the thickness, i.e. a traction
    (px/h, 0, pz/h) on the face x = 1, as consistent nodal forces of the 8-node
    quadratic faces (corner -A/12, mid-side +A/3 for a rectangular face of area A,
    exact for the affine faces used here); *CLOAD;
  * output on the regular (nel+1)^2 corner grid: mid-surface displacement u(z = 0)
    (a node plane: the number of layers must be even), ry = (ux_top - ux_bot)/h,
    rx = -(uy_top - uy_bot)/h (top z = +h/2, bottom z = -h/2), and
    rz = 1/2 (d uy/dx - d ux/dy) of the mid-surface field by finite differences on
    the output grid -- the definitions of the shell tool.

Usage (numpy only, /usr/bin/python3):
    /usr/bin/python3 tools/fea/flat_shell_solid_ccx.py --h 0.1 --px 1e7 --pz=-1e7 \
        --nel 80 --refine 1 --layers 4 --out /tmp/flat_solid_L10.csv \
        --compare tests/reference/flat_shell_L10_ccx.csv
    # mesh study: entries NEL[rREFINE][lLAYERS][gGRADE][zZGRADE][e20][f], no CSV
    /usr/bin/python3 tools/fea/flat_shell_solid_ccx.py --convergence 20,40,80 \
        --compare tests/reference/flat_shell_L10_ccx.csv
"""

import argparse
import os
import re
import resource
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import flat_shell_ccx as fs  # noqa: E402  (graded_axis, run_ccx, frd reader, ...)

NAMES = ["ux", "uy", "uz", "rx", "ry", "rz"]


# --------------------------------------------------------------------------- mesh
class SolidMesh:
    """Structured 20-node brick mesh: corner planes x = xc[a], y = yc[b], z = zc[c].

    Node lattice (2nx+1) x (2ny+1) x (2nz+1): corner planes plus mid-planes; a
    lattice point is a node when at most one of its indices is odd (serendipity).
    Nodes are numbered compactly, 1..nnode, in lattice order (i fastest, then j, k).
    """

    def __init__(self, xc, yc, zc):
        self.xc, self.yc, self.zc = (np.asarray(v, float) for v in (xc, yc, zc))
        self.nx, self.ny, self.nz = len(self.xc) - 1, len(self.yc) - 1, len(self.zc) - 1
        self.ni, self.nj, self.nk = 2 * self.nx + 1, 2 * self.ny + 1, 2 * self.nz + 1

        def lat(c):
            v = np.empty(2 * len(c) - 1)
            v[0::2] = c
            v[1::2] = 0.5 * (c[1:] + c[:-1])
            return v

        self.xl, self.yl, self.zl = lat(self.xc), lat(self.yc), lat(self.zc)
        I, J, K = np.meshgrid(np.arange(self.ni), np.arange(self.nj), np.arange(self.nk),
                              indexing="ij")
        valid = (I % 2 + J % 2 + K % 2) <= 1
        self.id = np.zeros((self.ni, self.nj, self.nk), dtype=np.int64)
        # lattice order with i fastest: iterate k, j, i -> transpose to (k, j, i)
        vt = valid.transpose(2, 1, 0)
        ids = np.zeros(vt.shape, dtype=np.int64)
        ids[vt] = np.arange(1, vt.sum() + 1)
        self.id = ids.transpose(2, 1, 0)
        self.nnode = int(vt.sum())

    def n(self, i, j, k):
        return int(self.id[i, j, k])

    def nodes(self):
        for k in range(self.nk):
            for j in range(self.nj):
                for i in range(self.ni):
                    nid = self.id[i, j, k]
                    if nid:
                        yield int(nid), self.xl[i], self.yl[j], self.zl[k]

    def elements(self):
        e = 0
        n = self.n
        for c in range(self.nz):
            for b in range(self.ny):
                for a in range(self.nx):
                    e += 1
                    i, j, k = 2 * a, 2 * b, 2 * c
                    # ccx/Abaqus C3D20 order: bottom corners 1-4 counter-clockwise
                    # seen from +z, top corners 5-8, bottom mid-edges 9-12 (1-2, 2-3,
                    # 3-4, 4-1), top mid-edges 13-16, vertical mid-edges 17-20.
                    yield e, (n(i, j, k), n(i + 2, j, k), n(i + 2, j + 2, k), n(i, j + 2, k),
                              n(i, j, k + 2), n(i + 2, j, k + 2), n(i + 2, j + 2, k + 2),
                              n(i, j + 2, k + 2),
                              n(i + 1, j, k), n(i + 2, j + 1, k), n(i + 1, j + 2, k),
                              n(i, j + 1, k),
                              n(i + 1, j, k + 2), n(i + 2, j + 1, k + 2),
                              n(i + 1, j + 2, k + 2), n(i, j + 1, k + 2),
                              n(i, j, k + 1), n(i + 2, j, k + 1), n(i + 2, j + 2, k + 1),
                              n(i, j + 2, k + 1))


def face_load_weights(yc, zc):
    """Consistent nodal weights (area) of a uniform traction on the face x = const,
    meshed with 8-node quadratic rectangles y in yc, z in zc.  Per face of area A:
    corners -A/12, mid-sides +A/3 (serendipity shape functions, affine face).
    Returns an array over the (2ny+1) x (2nz+1) face lattice (zero at face centres);
    the weights sum to the face area."""
    ny, nz = len(yc) - 1, len(zc) - 1
    w = np.zeros((2 * ny + 1, 2 * nz + 1))
    for b in range(ny):
        for c in range(nz):
            A = (yc[b + 1] - yc[b]) * (zc[c + 1] - zc[c])
            j, k = 2 * b, 2 * c
            for dj, dk in ((0, 0), (2, 0), (2, 2), (0, 2)):
                w[j + dj, k + dk] -= A / 12.0
            for dj, dk in ((1, 0), (2, 1), (1, 2), (0, 1)):
                w[j + dj, k + dk] += A / 3.0
    return w


def write_deck(path, mesh, h, px, pz, E, nu, elem="C3D20R", sym_sides=False, clamp="wall"):
    """clamp = "wall": all nodes of the face x = 0 fixed in x, y, z (welded rigid
    wall, the default).  clamp = "mean": ux = uy = 0 on the whole face, and for
    every node line (x = 0, y) through the thickness only the thickness mean of uz
    is zero (*EQUATION with consistent weights), so the clamped fibres may stretch
    as in the shell tool's Mindlin-type clamp (a diagnostic)."""
    out = [f"** flat_shell_solid_ccx.py: clamped square plate as a 3-D solid, {elem}",
           f"** h={h} E={E} nu={nu} px={px} pz={pz} mesh={mesh.nx}x{mesh.ny}x{mesh.nz}",
           "*NODE, NSET=NALL"]
    for nid, x, y, z in mesh.nodes():
        out.append(f"{nid}, {x:.15g}, {y:.15g}, {z:.15g}")
    out.append(f"*ELEMENT, TYPE={elem}, ELSET=EALL")
    for e, c in mesh.elements():
        s = ", ".join(str(k) for k in c)
        # ccx reads at most 16 entries per line: continue on the next line
        parts = s.split(", ")
        out.append(f"{e}, " + ", ".join(parts[:15]) + ",")
        out.append(", ".join(parts[15:]))
    left = [int(v) for v in mesh.id[0].ravel() if v]
    out.append("*NSET, NSET=LEFT")
    out.extend(str(v) for v in left)
    out.append("*MATERIAL, NAME=MAT")
    out.append("*ELASTIC")
    out.append(f"{E:.15g}, {nu:.15g}")
    out.append("*SOLID SECTION, ELSET=EALL, MATERIAL=MAT")
    if sym_sides:
        sides = sorted(int(v) for v in np.concatenate([mesh.id[:, 0].ravel(),
                                                       mesh.id[:, -1].ravel()]) if v)
        out.append("*NSET, NSET=SIDES")
        out.extend(str(v) for v in sides)
    kmid = int(np.argmin(np.abs(mesh.zl)))
    if clamp == "mean":
        t = np.diff(mesh.zc)
        out.append("*EQUATION")
        for j in range(mesh.nj):
            wz = np.zeros(mesh.nk)
            for c in range(mesh.nz):
                if j % 2 == 0:   # quadratic in z: Simpson weights per layer
                    wz[2 * c:2 * c + 3] += t[c] * np.array([1, 4, 1]) / 6.0
                else:            # only the layer corners are nodes: linear in z
                    wz[2 * c] += t[c] / 2.0
                    wz[2 * c + 2] += t[c] / 2.0
            ks = [k for k in range(mesh.nk) if wz[k] != 0.0]
            ks.remove(kmid)
            ks.insert(0, kmid)  # the mid-plane node's uz is the eliminated DOF
            terms = [f"{mesh.n(0, j, k)}, 3, {wz[k] / h:.12g}" for k in ks]
            out.append(str(len(terms)))
            for q in range(0, len(terms), 4):
                out.append(", ".join(terms[q:q + 4]))
    out.append("*STEP")
    out.append("*STATIC")
    out.append("*BOUNDARY")
    if clamp == "wall":
        out.append("LEFT, 1, 3, 0.0")
    elif clamp == "mean":
        out.append("LEFT, 1, 2, 0.0")
    else:
        raise ValueError(f"unknown clamp {clamp!r}")
    if sym_sides:
        out.append("SIDES, 2, 2, 0.0")
    out.append("*CLOAD")
    w = face_load_weights(mesh.yc, mesh.zc)
    i = mesh.ni - 1
    tx, tz = px / h, pz / h
    for j in range(mesh.nj):
        for k in range(mesh.nk):
            nid = mesh.id[i, j, k]
            if not nid or w[j, k] == 0.0:
                continue
            # at most 12 significant digits (see t_bracket_ccx.py: longer fields
            # were misread by ccx 2.20)
            if tx != 0.0:
                out.append(f"{nid}, 1, {tx * w[j, k]:.12g}")
            if tz != 0.0:
                out.append(f"{nid}, 3, {tz * w[j, k]:.12g}")
    out.append("*NODE OUTPUT")
    out.append("U")
    out.append("*NODE PRINT, NSET=LEFT, TOTALS=ONLY")
    out.append("RF")
    out.append("*END STEP")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


# --------------------------------------------------------------------------- solve
def solve(h, px, pz, nel, workdir, E=fs.E_DEFAULT, nu=fs.NU_DEFAULT, ccx="ccx",
          refine=1, grade=fs.GRADE_DEFAULT, ratio=0.5, layers=4, elem="C3D20R", zgrade=0,
          clamp="wall"):
    """nel: output grid; refine: FE elements per output interval; grade: geometric
    refinement levels towards x = 0; layers: uniform layers through the thickness
    (even); zgrade: extra geometric splits of the top and bottom layers towards
    z = +-h/2 (ratio 1/2; resolves the clamp-edge singularity at x = 0, z = +-h/2)."""
    if layers % 2:
        raise ValueError("--layers must be even (the mid-surface is a node plane)")
    xc = fs.graded_axis(nel * refine, 1.0, grade, 0, ratio)
    yc = fs.graded_axis(nel * refine, 1.0, 0, 0, ratio)
    zc = fs.graded_axis(layers, h, zgrade, zgrade, 0.5) - h / 2
    zc[np.abs(zc) < 1e-12 * h] = 0.0
    mesh = SolidMesh(xc, yc, zc)
    job = "flat_solid"
    write_deck(os.path.join(workdir, job + ".inp"), mesh, h, px, pz, E, nu, elem,
               clamp=clamp)
    dt = fs.run_ccx(workdir, job, ccx)
    maxrss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0 ** 2  # GB
    coords, disp = fs.read_frd_binary(os.path.join(workdir, job + ".frd"))
    rf = fs.read_rf_totals(os.path.join(workdir, job + ".dat"))
    gx = [int(np.argmin(np.abs(xc - k / nel))) for k in range(nel + 1)]
    gy = [int(np.argmin(np.abs(yc - k / nel))) for k in range(nel + 1)]
    assert np.allclose(xc[gx], np.arange(nel + 1) / nel, atol=1e-12)
    assert np.allclose(yc[gy], np.arange(nel + 1) / nel, atol=1e-12)
    ktop = 2 * mesh.nz  # lattice indices of z = 0 and z = +h/2
    kmid = int(np.argmin(np.abs(mesh.zl)))
    assert abs(mesh.zl[kmid]) < 1e-12 and kmid % 2 == 0

    def field(k):
        F = np.zeros((nel + 1, nel + 1, 3))  # [b (y), a (x)]
        for b, jy in enumerate(gy):
            for a, ix in enumerate(gx):
                nid = mesh.n(2 * ix, 2 * jy, k)
                x, y, z = coords[nid]
                if abs(x - mesh.xc[ix]) > 1e-9 or abs(y - mesh.yc[jy]) > 1e-9 \
                        or abs(z - mesh.zl[k]) > 1e-9:
                    raise RuntimeError(f"node {nid}: coordinates {coords[nid]} off grid")
                F[b, a] = disp[nid]
        return F

    U, Ut, Ub = field(kmid), field(ktop), field(0)
    ry = (Ut[..., 0] - Ub[..., 0]) / h
    rx = -(Ut[..., 1] - Ub[..., 1]) / h
    g = np.arange(nel + 1) / nel
    rz = fs.drilling_rotation(U, g, g)
    # through-thickness profile of ux at the output grid: deviation of the
    # mid-plane value from the top/bottom mean (thickness non-linearity)
    diag = {"output grid: max|u_mid-(u_top+u_bot)/2| (x,y,z)":
            np.abs(U - 0.5 * (Ut + Ub)).max(axis=(0, 1)),
            "output grid: max|uz_top-uz_bot| (thickness change)":
            np.abs(Ut[..., 2] - Ub[..., 2]).max()}
    return dict(nel=nel, U=U, rx=rx, ry=ry, rz=rz, Ut=Ut, Ub=Ub, rf=rf, time=dt,
                maxrss=maxrss, mesh=(mesh.nx, mesh.ny, mesh.nz), nnode=mesh.nnode,
                nelem=mesh.nx * mesh.ny * mesh.nz, diag=diag)


def strip_check(a, base):
    """Cylindrical-bending strip (the shell tool's check): x in [0, 1], y in [0, 0.5]
    (2 elements), uy = 0 on the faces y = 0 and y = 0.5 (plane strain), same clamp
    and load.  Tip values (x = 1, z = 0, mean over y) against Timoshenko with
    E' = E/(1-nu^2) and ks = 1, 5/6."""
    Ep, G = a.E / (1 - a.nu ** 2), a.E / (2 * (1 + a.nu))
    I, L = a.h ** 3 / 12.0, 1.0
    print("| x mesh (nel, grade) | layers | zgrade | elem | clamp | uz_tip | ry_tip | "
          "uz / Timo(ks=1) | uz / Timo(ks=5/6) | ry / exact |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for s in a.strip.split(","):
        m = SPEC.match(s.strip())
        nel = int(m.group(1))
        layers = int(m.group(3) or a.layers)
        grade = int(m.group(4)) if m.group(4) is not None else a.grade
        zgrade = int(m.group(5)) if m.group(5) is not None else a.zgrade
        elem = "C3D20" if m.group(6) else a.elem
        xc = fs.graded_axis(nel, 1.0, grade, 0, a.ratio)
        yc = np.array([0.0, 0.25, 0.5])
        zc = fs.graded_axis(layers, a.h, zgrade, zgrade, 0.5) - a.h / 2
        zc[np.abs(zc) < 1e-12 * a.h] = 0.0
        mesh = SolidMesh(xc, yc, zc)
        wd = os.path.join(base, "strip_" + s.strip())
        os.makedirs(wd, exist_ok=True)
        clamp = "mean" if m.group(7) else a.clamp
        write_deck(os.path.join(wd, "strip.inp"), mesh, a.h, a.px, a.pz, a.E, a.nu, elem,
                   sym_sides=True, clamp=clamp)
        fs.run_ccx(wd, "strip", a.ccx)
        coords, disp = fs.read_frd_binary(os.path.join(wd, "strip.frd"))
        kmid = int(np.argmin(np.abs(mesh.zl)))
        i = mesh.ni - 1
        uz = np.mean([disp[mesh.n(i, j, kmid)][2] for j in (0, 2, 4)])
        ry = np.mean([(disp[mesh.n(i, j, 2 * mesh.nz)][0] - disp[mesh.n(i, j, 0)][0]) / a.h
                      for j in (0, 2, 4)])
        t1 = a.pz * L ** 3 / (3 * Ep * I) + a.pz * L / (G * a.h)
        t56 = a.pz * L ** 3 / (3 * Ep * I) + a.pz * L / (5.0 / 6.0 * G * a.h)
        rye = -a.pz * L ** 2 / (2 * Ep * I)
        print(f"| {nel}, g{grade} ({mesh.nx} el.) | {layers} | {zgrade} | {elem} | {clamp} | {uz:.7e} | "
              f"{ry:.7e} | {uz / t1:.6f} | {uz / t56:.6f} | {ry / rye:.6f} |", flush=True)
    print(f"Timoshenko E': ks=1 uz = {t1:.7e}, ks=5/6 uz = {t56:.7e}, ry = {rye:.7e}")


def stack(res):
    return np.concatenate([res["U"], res["rx"][..., None], res["ry"][..., None],
                           res["rz"][..., None]], axis=-1)


def read_csv_grid(path):
    d = np.loadtxt(path, delimiter=",", skiprows=1)
    n = int(round(np.sqrt(d.shape[0]))) - 1
    return n, d[:, 2:8].reshape(n + 1, n + 1, 6)  # rows sorted by y then x


def rel_l2(a, b, keep=None):
    """||a - b||_2 / ||b||_2 per column over the grid (optionally columns x >= ...)."""
    if keep is not None:
        a, b = a[:, keep], b[:, keep]
    return [np.linalg.norm(a[..., k] - b[..., k]) / np.linalg.norm(b[..., k])
            for k in range(6)]


def rel_max(a, b, keep=None):
    """max|a - b| / max|b| per column (b's maximum over the whole grid)."""
    bm = np.abs(b).max(axis=(0, 1))
    if keep is not None:
        a, b = a[:, keep], b[:, keep]
    return [np.abs(a[..., k] - b[..., k]).max() / bm[k] for k in range(6)]


def on_grid(F, n_from, n_to):
    if n_from % n_to:
        raise ValueError(f"grid {n_from} is not a multiple of {n_to}")
    s = n_from // n_to
    return F[::s, ::s]


def compare(sol, n_sol, ref_path, label="solid vs shell reference"):
    n_ref, R = read_csv_grid(ref_path)
    n = min(n_sol, n_ref)
    S, R = on_grid(sol, n_sol, n), on_grid(R, n_ref, n)
    keep = np.arange(n + 1) / n >= 0.1 - 1e-12
    print(f"\n{label} ({ref_path}), on the {n + 1}x{n + 1} grid:")
    print("| measure | region | " + " | ".join(NAMES) + " |")
    print("|---" * (len(NAMES) + 2) + "|")
    for tag, f in (("rel L2", rel_l2), ("max/max", rel_max)):
        for reg, kp in (("all", None), ("x >= 0.1", keep)):
            print(f"| {tag} | {reg} | " + " | ".join(f"{v:.3e}" for v in f(S, R, kp)) + " |")
    # signed mean ratio solid/shell, weighted by the reference field (which way)
    print("| <S.R>/<R.R> | all | " + " | ".join(
        f"{np.sum(S[..., k] * R[..., k]) / np.sum(R[..., k] ** 2):.5f}" for k in range(6)) + " |")
    print("| <S.R>/<R.R> | x >= 0.1 | " + " | ".join(
        f"{np.sum(S[:, keep, k] * R[:, keep, k]) / np.sum(R[:, keep, k] ** 2):.5f}"
        for k in range(6)) + " |")
    m = n // 2
    print(f"\ntip (x=1, y=0.5) and (x=0.5, y=0.5):")
    print("| point | model | " + " | ".join(NAMES) + " |")
    print("|---" * (len(NAMES) + 2) + "|")
    for pt, (b, a) in (("(1, 0.5)", (m, n)), ("(0.5, 0.5)", (m, m)), ("(1, 0)", (0, n))):
        print(f"| {pt} | solid | " + " | ".join(f"{v:.7e}" for v in S[b, a]) + " |")
        print(f"| {pt} | shell | " + " | ".join(f"{v:.7e}" for v in R[b, a]) + " |")
        print(f"| {pt} | solid/shell-1 | " + " | ".join(
            (f"{S[b, a, k] / R[b, a, k] - 1:+.4e}" if abs(R[b, a, k]) > 0 else "-")
            for k in range(6)) + " |")


def report(res, h, px, pz):
    n = res["nel"]
    m = n // 2
    U, ry = res["U"], res["ry"]
    nx, ny, nz = res["mesh"]
    print(f"output grid nel={n}, FE mesh {nx}x{ny}x{nz} bricks ({res['nelem']} elements, "
          f"{res['nnode']} nodes), ccx {res['time']:.1f} s, max RSS {res['maxrss']:.2f} GB")
    print(f"tip (x=1, y=0.5): ux = {U[m, n, 0]:.7e}  uz = {U[m, n, 2]:.7e}  "
          f"ry = {ry[m, n]:.7e}")
    print(f"  reaction total at x=0: {res['rf']}  (applied: {px:.6e}, 0, {pz:.6e})")
    asym = np.abs(U[..., 1] + U[::-1, :, 1]).max()
    print(f"  symmetry: max|uy(y)+uy(W-y)| = {asym:.3e} (max|uy| = {np.abs(U[..., 1]).max():.3e})")
    for k, v in res["diag"].items():
        print(f"  {k}: {v}")


def write_csv(path, res):
    fs.write_csv(path, res)


SPEC = re.compile(r"^(\d+)(?:r(\d+))?(?:l(\d+))?(?:g(\d+))?(?:z(\d+))?(e20)?(f)?$")


def convergence(a, base):
    rows, fields = [], []
    specs = a.convergence.split(",")
    for s in specs:
        m = SPEC.match(s.strip())
        if not m:
            raise SystemExit(f"bad --convergence entry {s!r}: NEL[rREFINE][lLAYERS][gGRADE][zZGRADE][e20][f]")
        nel = int(m.group(1))
        refine = int(m.group(2) or a.refine)
        layers = int(m.group(3) or a.layers)
        grade = int(m.group(4)) if m.group(4) is not None else a.grade
        zgrade = int(m.group(5)) if m.group(5) is not None else a.zgrade
        elem = "C3D20" if m.group(6) else a.elem
        wd = os.path.join(base, s.strip())
        os.makedirs(wd, exist_ok=True)
        res = solve(a.h, a.px, a.pz, nel, wd, a.E, a.nu, a.ccx, refine, grade, a.ratio,
                    layers, elem, zgrade, "mean" if m.group(7) else a.clamp)
        n = nel
        U, ry = res["U"], res["ry"]
        nx, ny, nz = res["mesh"]
        rows.append((s, U[n // 2, n, 0], U[n // 2, n, 2], ry[n // 2, n], res, nel))
        print(f"{s:>10s}: {elem} {nx}x{ny}x{nz} ({res['nnode']} nodes)  ux_tip={U[n // 2, n, 0]:.7e}"
              f"  uz_tip={U[n // 2, n, 2]:.7e}  ry_tip={ry[n // 2, n]:.7e}  "
              f"ccx {res['time']:.1f} s, RSS {res['maxrss']:.2f} GB, RF {res['rf']}", flush=True)
        fields.append((nel, stack(res)))
        if a.save_dir:
            os.makedirs(a.save_dir, exist_ok=True)
            write_csv(os.path.join(a.save_dir, f"solid_{s.strip()}.csv"), res)
    ref = rows[-1]
    print(f"\nrelative to {ref[0]}:")
    print("| entry | FE mesh | nodes | ccx [s] | ux_tip | uz_tip | ry_tip | d ux | d uz | d ry |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        res = r[4]
        print(f"| {r[0]} | {'x'.join(map(str, res['mesh']))} | {res['nnode']} | "
              f"{res['time']:.0f} | {r[1]:.7e} | {r[2]:.7e} | {r[3]:.7e} | "
              f"{(r[1] / ref[1] - 1) * 100:+.4f}% | {(r[2] / ref[2] - 1) * 100:+.4f}% | "
              f"{(r[3] / ref[3] - 1) * 100:+.4f}% |")
    n0 = min(f[0] for f in fields)
    nr, Fr = fields[-1]
    Fr = on_grid(Fr, nr, n0)
    keep = np.arange(n0 + 1) / n0 >= 0.1 - 1e-12
    for tag, fun in (("rel L2 ||F - F_ref|| / ||F_ref||", rel_l2),
                     ("max|F - F_ref| / max|F_ref|", rel_max)):
        print(f"\nfield differences vs {ref[0]} on the {n0 + 1}x{n0 + 1} grid, {tag}:")
        print("| entry | region | " + " | ".join(NAMES) + " |")
        print("|---" * (len(NAMES) + 2) + "|")
        for r, (nel, F) in zip(rows[:-1], fields[:-1]):
            Fc = on_grid(F, nel, n0)
            for reg, kp in (("all", None), ("x >= 0.1", keep)):
                print(f"| {r[0]} | {reg} | " + " | ".join(f"{v:.2e}" for v in fun(Fc, Fr, kp))
                      + " |")
    if a.compare:
        for r, (nel, F) in zip(rows, fields):
            compare(F, nel, a.compare, label=f"{r[0]} vs shell reference")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--h", type=float, default=0.1, help="thickness [m] (0.1)")
    p.add_argument("--px", type=float, default=1e7, help="edge load in +x [N/m] (1e7)")
    p.add_argument("--pz", type=float, default=-1e7, help="edge load in z [N/m] (-1e7)")
    p.add_argument("--nel", type=int, default=40, help="output grid intervals per side (40)")
    p.add_argument("--refine", type=int, default=1, help="FE elements per output interval (1)")
    p.add_argument("--grade", type=int, default=fs.GRADE_DEFAULT,
                   help="geometric refinement levels towards x=0 (%d)" % fs.GRADE_DEFAULT)
    p.add_argument("--ratio", type=float, default=0.5, help="grading ratio (0.5)")
    p.add_argument("--layers", type=int, default=4, help="elements through the thickness, "
                   "even (4)")
    p.add_argument("--zgrade", type=int, default=0, help="geometric splits of the top and "
                   "bottom layers towards z = +-h/2 (0)")
    p.add_argument("--clamp", default="wall", choices=["wall", "mean"],
                   help="wall: face x=0 fully fixed (default); mean: ux=uy=0 on the face, "
                   "thickness mean of uz = 0 on each fibre (shell-like, diagnostic)")
    p.add_argument("--elem", default="C3D20R", choices=["C3D20R", "C3D20"])
    p.add_argument("--E", type=float, default=fs.E_DEFAULT)
    p.add_argument("--nu", type=float, default=fs.NU_DEFAULT)
    p.add_argument("--out", help="CSV to write (x,y,ux,uy,uz,rx,ry,rz); not written by default")
    p.add_argument("--compare", help="shell reference CSV to compare with")
    common.add_work_args(p)
    p.add_argument("--convergence", help="comma-separated entries NEL[rREFINE][lLAYERS]"
                   "[gGRADE][zZGRADE][e20][f] (e20: C3D20; f: --clamp mean): mesh study, field differences against the "
                   "last entry")
    p.add_argument("--strip", help="comma-separated entries NEL[lLAYERS][gGRADE][zZGRADE]"
                   "[e20][f]: cylindrical-bending strip check (tip values only)")
    p.add_argument("--save-dir", help="with --convergence: write each level's CSV here")
    a = p.parse_args(argv)
    with common.work_dir(a, "flat_solid_ccx_") as base:
        if a.strip:
            strip_check(a, base)
            return 0
        if a.convergence:
            convergence(a, base)
            return 0
        res = solve(a.h, a.px, a.pz, a.nel, base, a.E, a.nu, a.ccx, a.refine, a.grade,
                    a.ratio, a.layers, a.elem, a.zgrade, a.clamp)
        report(res, a.h, a.px, a.pz)
        if a.out:
            write_csv(a.out, res)
            print(f"wrote {a.out}")
        if a.compare:
            compare(stack(res), a.nel, a.compare)
    return 0


if __name__ == "__main__":
    sys.exit(main())
