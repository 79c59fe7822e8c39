#!/usr/bin/python3
r"""3-D solid CalculiX (ccx) model of the curved panel (seed paper §7.2).

The same cylindrical panels as `curved_panel_ccx.py` (axis along x,
X(x, theta) = (x, R cos theta, R sin theta), x in [0, L], theta in [75, 90] deg,
h = 0.1 m, E = 200e9 Pa, nu = 0.27, linear static, generator theta = 75 deg
clamped, line load pz (global z, N per metre) on the free generator theta = 90 deg,
curved ends free), but meshed as a genuine 3-D solid: C3D20R (or C3D20) bricks
with `--layers` elements through the thickness, radius r in [R - h/2, R + h/2]
(the solid's mid-surface r = R is the shell's).  Its purpose is to measure how far
the shell references (`tests/reference/curved_panel_R{3,1}_ccx.csv`, S8 = one layer
of expanded C3D20 bricks with the plane-stress "ps" material, a fibre clamp and a
nodal line load) are from 3-D elasticity.  The material here is plain isotropic.

  * mesh: the (x, theta) lattice of the shell tool (output grid split `--refine`
    times, uniform in x, the hoop direction geometrically graded towards the clamp,
    `--grade` levels, ratio `--ratio`) times `--layers` uniform layers in r; all
    nodes, mid-side nodes included, lie exactly on their arcs (r, theta);
  * clamp: every node of the face theta = 75 deg (the whole thickness) fixed in
    x, y, z -- the welded clamp of `flat_shell_solid_ccx.py`;
  * load: the line load spread uniformly over the thickness of the end face
    theta = 90 deg (the plane y = 0, x in [0, L], z in [R - h/2, R + h/2]), i.e. a
    traction (0, 0, pz/h), as consistent nodal forces of the 8-node faces
    (`flat_shell_solid_ccx.face_load_weights`, exact for this flat rectangular
    face).  Same resultant and zero moment about the mid-surface line as the
    shell's line load on the mid-surface nodes; a line load on one node line of a
    solid would be a (log-)singular 2-D point load whose local displacement does
    not converge with the mesh;
  * output: the shell tool's CSV (x,theta_deg,y,z,ux,uy,uz,rx,ry,rz, global axes,
    rows sorted by theta then x) on the same regular corner grid, with its
    definitions (`curved_panel_ccx.rotations`): u = displacement of the node on
    r = R (a node plane: the number of layers must be even),
    r_perp = n x (u_top - u_bot)/h with top r = R + h/2, bottom r = R - h/2
    (for a flat plate this is the flat solid tool's rx = -duy/h, ry = dux/h), and
    the drilling r.n = 1/2 (du_axial/ds_hoop - du_hoop/ds_axial) of the
    mid-surface field by finite differences on the output grid.

It reuses, unchanged: `flat_shell_solid_ccx.SolidMesh` (20-node lattice and
connectivity) and `face_load_weights`, `flat_shell_ccx.graded_axis`, `run_ccx`,
`read_frd_binary`, `read_rf_totals`, and `curved_panel_ccx.auto_grade`,
`rotations`, `write_csv`, `THETA_FREE_DEG` and the defaults.

Usage (numpy only, /usr/bin/python3):
    /usr/bin/python3 tools/fea/curved_panel_solid_ccx.py --R 3 \
        --out tests/reference/curved_panel_R3_solid_ccx.csv \
        --compare tests/reference/curved_panel_R3_ccx.csv
    # mesh study: entries NAXxNHO or N, optional rREFINE lLAYERS gGRADE e20 (C3D20);
    # field differences against the last entry on the coarsest grid; with --out the
    # last entry's CSV is written (how the committed references were made)
    /usr/bin/python3 tools/fea/curved_panel_solid_ccx.py --R 1 --convergence 30,30l8,60 \
        --compare tests/reference/curved_panel_R1_ccx.csv \
        --out tests/reference/curved_panel_R1_solid_ccx.csv
(write a negative load as --pz=-1e7).
"""

import argparse
import math
import os
import re
import resource
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import flat_shell_ccx as fs  # noqa: E402
import flat_shell_solid_ccx as fss  # noqa: E402
import curved_panel_ccx as cp  # noqa: E402

NAMES = ["u1", "u2", "un", "r1", "r2", "rn"]   # local: axial, hoop, normal
# Default hoop grading at the clamp: smallest element >= GRADE_MIN_REL * h.  The
# welded clamp has a stress singularity at its two edges r = R +- h/2; the grading
# resolves it (README: grading study).  Same default as the shell tool.
GRADE_MIN_REL = 1e-3


class PanelSolidMesh(fss.SolidMesh):
    """SolidMesh on the parameter lattice (x, t, s): x axial, t = theta - theta0
    (t = 0 the clamp), s = the depth below the outer surface minus h/2, i.e.
    r = R - s.  (x, t, r) is left-handed (e_axial x e_hoop = -n), so the lattice
    runs inwards to keep SolidMesh's element node order right-handed (positive
    Jacobians; checked in `check_jacobian`).  Lattice k = 0 is the outer surface
    r = R + h/2, k = 2 nz the inner one."""

    def __init__(self, xc, tc, sc, R, theta0):
        super().__init__(xc, tc, sc)
        self.R, self.theta0 = float(R), float(theta0)

    def pos_lat(self, i, j, k):
        th = self.theta0 + self.yl[j]
        r = self.R - self.zl[k]
        return self.xl[i], r * math.cos(th), r * math.sin(th)

    def nodes(self):
        for k in range(self.nk):
            for j in range(self.nj):
                for i in range(self.ni):
                    nid = self.id[i, j, k]
                    if nid:
                        yield (int(nid),) + self.pos_lat(i, j, k)


def check_jacobian(mesh):
    """Sign of det(dX/dxi) at the centre of the first element (must be > 0)."""
    _, conn = next(mesh.elements())
    pos = {nid: (x, y, z) for nid, x, y, z in mesh.nodes() if nid in set(conn)}
    X = np.array([pos[n] for n in conn])
    # C3D20 input order = cp._HEX20 order (corners, bottom/top mid-edges, vertical)
    J = X.T @ cp._hex20_dN(np.zeros(3))
    return np.linalg.det(J)


def write_deck(path, mesh, h, pz, E, nu, elem="C3D20R"):
    out = [f"** curved_panel_solid_ccx.py: cylindrical panel as a 3-D solid, {elem}",
           f"** R={mesh.R} theta0={math.degrees(mesh.theta0)} deg h={h} E={E} nu={nu} "
           f"pz={pz} mesh={mesh.nx}x{mesh.ny}x{mesh.nz}",
           "*NODE, NSET=NALL"]
    for nid, x, y, z in mesh.nodes():
        out.append(f"{nid}, {x:.15g}, {y:.15g}, {z:.15g}")
    out.append(f"*ELEMENT, TYPE={elem}, ELSET=EALL")
    for e, c in mesh.elements():
        parts = [str(k) for k in c]
        out.append(f"{e}, " + ", ".join(parts[:15]) + ",")
        out.append(", ".join(parts[15:]))
    out.append("*NSET, NSET=CLAMP")
    out.extend(str(int(v)) for v in mesh.id[:, 0, :].ravel() if v)
    out.append("*MATERIAL, NAME=MAT")
    out.append("*ELASTIC")
    out.append(f"{E:.15g}, {nu:.15g}")
    out.append("*SOLID SECTION, ELSET=EALL, MATERIAL=MAT")
    out.append("*STEP")
    out.append("*STATIC")
    out.append("*BOUNDARY")
    out.append("CLAMP, 1, 3, 0.0")
    out.append("*CLOAD")
    # end face theta = 90 deg: the plane y = 0 spanned by x and z = R - s; its
    # 8-node faces are affine rectangles (x in xc, s in sc)
    w = fss.face_load_weights(mesh.xc, mesh.zc)
    j = mesh.nj - 1
    tz = pz / h
    for i in range(mesh.ni):
        for k in range(mesh.nk):
            nid = mesh.id[i, j, k]
            if nid and w[i, k] != 0.0:
                out.append(f"{nid}, 3, {tz * w[i, k]:.12g}")  # <= 12 digits (ccx 2.20)
    out.append("*NODE OUTPUT")
    out.append("U")
    out.append("*NODE PRINT, NSET=CLAMP, TOTALS=ONLY")
    out.append("RF")
    out.append("*END STEP")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def solve(R, h, pz, nax, nho, workdir, L=cp.L_DEFAULT,
          span=math.radians(cp.SPAN_DEFAULT_DEG), E=cp.E_DEFAULT, nu=cp.NU_DEFAULT,
          ccx="ccx", refine=1, grade=None, ratio=0.5, layers=4, elem="C3D20R",
          grade_min_rel=GRADE_MIN_REL):
    if layers % 2:
        raise ValueError("--layers must be even (the mid-surface is a node plane)")
    theta0 = math.radians(cp.THETA_FREE_DEG) - span
    if grade is None:
        grade = cp.auto_grade(R * span / (nho * refine), h, grade_min_rel, ratio)
    xc = fs.graded_axis(nax * refine, L, 0, 0, ratio)
    tc = fs.graded_axis(nho * refine, span, grade, 0, ratio)
    sc = np.linspace(-h / 2, h / 2, layers + 1)
    sc[layers // 2] = 0.0
    mesh = PanelSolidMesh(xc, tc, sc, R, theta0)
    det = check_jacobian(mesh)
    if det <= 0:
        raise RuntimeError(f"negative Jacobian {det}")
    job = "panel_solid"
    write_deck(os.path.join(workdir, job + ".inp"), mesh, h, pz, E, nu, elem)
    dt = fs.run_ccx(workdir, job, ccx)
    maxrss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0 ** 2
    coords, disp = fs.read_frd_binary(os.path.join(workdir, job + ".frd"))
    rf = fs.read_rf_totals(os.path.join(workdir, job + ".dat"))
    gx = [int(np.argmin(np.abs(xc - k * L / nax))) for k in range(nax + 1)]
    gt = [int(np.argmin(np.abs(tc - k * span / nho))) for k in range(nho + 1)]
    assert np.allclose(xc[gx], np.arange(nax + 1) * L / nax, atol=1e-12)
    assert np.allclose(tc[gt], np.arange(nho + 1) * span / nho, atol=1e-14)
    kout, kmid, kin = 0, layers, 2 * layers   # lattice k of r = R + h/2, R, R - h/2
    assert abs(mesh.zl[kmid]) < 1e-15

    def field(k):
        F = np.zeros((nho + 1, nax + 1, 3))   # [b (hoop), a (axial)]
        for b, jt in enumerate(gt):
            for a, ix in enumerate(gx):
                nid = mesh.n(2 * ix, 2 * jt, k)
                X = np.array(mesh.pos_lat(2 * ix, 2 * jt, k))
                if np.abs(np.array(coords[nid]) - X).max() > 1e-9:
                    raise RuntimeError(f"node {nid}: coordinates {coords[nid]} off grid")
                F[b, a] = disp[nid]
        return F

    U, Ut, Ub = field(kmid), field(kout), field(kin)
    xg = np.arange(nax + 1) * L / nax
    xg[-1] = L
    thg = theta0 + np.arange(nho + 1) * span / nho
    thg[-1] = math.radians(cp.THETA_FREE_DEG)
    r, r_perp, r_n = cp.rotations(U, Ut - Ub, h, xg, thg, R)
    c, s = np.cos(thg)[:, None], np.sin(thg)[:, None]
    Dn = (Ut - Ub)[..., 1] * c + (Ut - Ub)[..., 2] * s
    diag = {"output grid: max|u_mid-(u_top+u_bot)/2| (x,y,z)":
            np.abs(U - 0.5 * (Ut + Ub)).max(axis=(0, 1)),
            "output grid: max|(u_top-u_bot).n| (thickness change) [m]": np.abs(Dn).max(),
            "Jacobian det at element 1 centre": det}
    return dict(U=U, r=r, r_perp=r_perp, xg=xg, thg=thg, R=R, L=L, span=span, h=h,
                pz=pz, nax=nax, nho=nho, rf=rf, time=dt, maxrss=maxrss, grade=grade,
                mesh=(mesh.nx, mesh.ny, mesh.nz), nnode=mesh.nnode,
                nelem=mesh.nx * mesh.ny * mesh.nz, diag=diag, elem=elem,
                smallest=R * (tc[1] - tc[0]))


# --------------------------------------------------------------------------- compare
def local(F, thg):
    """Global (ux..rz) [b, a, 6] -> local (u1, u2, un, r1, r2, rn)."""
    c, s = np.cos(thg)[:, None], np.sin(thg)[:, None]
    out = []
    for o in (0, 3):
        x, y, z = F[..., o], F[..., o + 1], F[..., o + 2]
        out += [x, -s * y + c * z, c * y + s * z]
    return np.stack(out, axis=-1)


def stack(res):
    return np.concatenate([res["U"], res["r"]], axis=-1)


def read_csv_grid(path):
    """Shell-tool CSV -> (nax, nho, thg [rad], F [b, a, 6] global)."""
    d = np.loadtxt(path, delimiter=",", skiprows=1)
    xs, ts = np.unique(d[:, 0]), np.unique(d[:, 1])
    F = d[:, 4:10].reshape(len(ts), len(xs), 6)
    return len(xs) - 1, len(ts) - 1, np.radians(ts), F


def rel_l2(a, b):
    return [np.linalg.norm(a[..., k] - b[..., k]) / np.linalg.norm(b[..., k])
            for k in range(a.shape[-1])]


def sub(F, n_from, n_to):
    if n_from % n_to:
        raise ValueError(f"grid {n_from} is not a multiple of {n_to}")
    return F[::n_from // n_to]


def compare(res, ref_path):
    nax, nho, thr, Fr = read_csv_grid(ref_path)
    S = stack(res)
    na, nh = min(nax, res["nax"]), min(nho, res["nho"])
    S = sub(sub(S, res["nho"], nh).swapaxes(0, 1), res["nax"], na).swapaxes(0, 1)
    Fr = sub(sub(Fr, nho, nh).swapaxes(0, 1), nax, na).swapaxes(0, 1)
    th = sub(res["thg"], res["nho"], nh)
    Sl, Rl = local(S, th), local(Fr, th)
    print(f"\nsolid vs shell reference {ref_path}, {na + 1}x{nh + 1} grid, local components:")
    print("| measure | " + " | ".join(NAMES) + " |")
    print("|---" * (len(NAMES) + 1) + "|")
    print("| rel L2 ||S-R||/||R|| | " + " | ".join(f"{v:.3e}" for v in rel_l2(Sl, Rl)) + " |")
    print("| <S.R>/<R.R> | " + " | ".join(
        f"{np.sum(Sl[..., k] * Rl[..., k]) / np.sum(Rl[..., k] ** 2):.5f}" for k in range(6))
        + " |")
    m = na // 2
    print("| tip (L/2, 90) solid | " + " | ".join(f"{v:.6e}" for v in Sl[-1, m]) + " |")
    print("| tip (L/2, 90) shell | " + " | ".join(f"{v:.6e}" for v in Rl[-1, m]) + " |")


def report(res):
    nx, ny, nz = res["mesh"]
    m = res["nax"] // 2
    U, r = res["U"], res["r"]
    print(f"R={res['R']} output grid {res['nax']}x{res['nho']}, FE mesh {nx}x{ny}x{nz} "
          f"{res['elem']} ({res['nelem']} elements, {res['nnode']} nodes, hoop grade "
          f"{res['grade']}, smallest clamp element {res['smallest']:.3e} m), "
          f"ccx {res['time']:.1f} s, max RSS {res['maxrss']:.2f} GB")
    print(f"(L/2, 90deg): u = {U[-1, m, 0]:.7e} {U[-1, m, 1]:.7e} {U[-1, m, 2]:.7e}  "
          f"r = {r[-1, m, 0]:.7e} {r[-1, m, 1]:.7e} {r[-1, m, 2]:.7e}")
    print(f"  clamp reaction totals (ccx): {res['rf']}  (applied: 0, 0, "
          f"{res['pz'] * res['L']:.6e})")
    F = stack(res)
    sgn = [-1, 1, 1, 1, -1, -1]
    worst = max(np.abs(F[..., k] - sgn[k] * F[:, ::-1, k]).max() / np.abs(F[..., k]).max()
                for k in range(6))
    print(f"  symmetry about x = L/2: max_k max|f -/+ f(L-x)| / max|f| = {worst:.2e}")
    for k, v in res["diag"].items():
        print(f"  {k}: {v}")


SPEC = re.compile(r"^(\d+)(?:x(\d+))?(?:r(\d+))?(?:l(\d+))?(?:g(\d+))?(e20)?$")


def convergence(a, base):
    fields = []
    for s in a.convergence.split(","):
        s = s.strip()
        m = SPEC.match(s)
        if not m:
            raise SystemExit(f"bad entry {s!r}: NAX[xNHO][rREFINE][lLAYERS][gGRADE][e20]")
        nax = int(m.group(1))
        nho = int(m.group(2) or nax)
        refine = int(m.group(3) or a.refine)
        layers = int(m.group(4) or a.layers)
        grade = int(m.group(5)) if m.group(5) is not None else a.grade
        elem = "C3D20" if m.group(6) else a.elem
        wd = os.path.join(base, s)
        os.makedirs(wd, exist_ok=True)
        res = solve(a.R, a.h, a.pz, nax, nho, wd, a.L, math.radians(a.span_deg), a.E,
                    a.nu, a.ccx, refine, grade, a.ratio, layers, elem, a.grade_min_rel)
        print(f"--- {s}")
        report(res)
        sys.stdout.flush()
        fields.append((s, res))
    na0 = min(r["nax"] for _, r in fields)
    nh0 = min(r["nho"] for _, r in fields)

    def on(res):
        F = sub(sub(stack(res), res["nho"], nh0).swapaxes(0, 1), res["nax"], na0)
        return local(F.swapaxes(0, 1), sub(res["thg"], res["nho"], nh0))

    ref = on(fields[-1][1])
    print(f"\nrel L2 field differences vs {fields[-1][0]} on the {na0 + 1}x{nh0 + 1} grid "
          "(local components):")
    print("| entry | FE mesh | nodes | ccx s | " + " | ".join(NAMES) + " |")
    print("|---" * (len(NAMES) + 4) + "|")
    for s, res in fields:
        d = rel_l2(on(res), ref)
        print(f"| {s} | {'x'.join(map(str, res['mesh']))} | {res['nnode']} | "
              f"{res['time']:.0f} | " + " | ".join(f"{v:.2e}" for v in d) + " |")
    print("\nrel L2 field differences between consecutive entries (local components):")
    print("| entries | " + " | ".join(NAMES) + " |")
    print("|---" * (len(NAMES) + 1) + "|")
    for (s0, r0), (s1, r1) in zip(fields[:-1], fields[1:]):
        d = rel_l2(on(r0), on(r1))
        print(f"| {s0} vs {s1} | " + " | ".join(f"{v:.2e}" for v in d) + " |")
    if a.compare:
        for s, res in fields:
            print(f"--- {s}")
            compare(res, a.compare)
    if a.out:
        cp.write_csv(a.out, fields[-1][1])
        print(f"wrote {a.out} (entry {fields[-1][0]})")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--R", type=float, default=3.0, help="mid-surface radius [m] (3)")
    p.add_argument("--h", type=float, default=0.1, help="thickness [m] (0.1)")
    p.add_argument("--pz", type=float, default=-1e7,
                   help="line load on the free edge, global z [N/m] (-1e7)")
    p.add_argument("--L", type=float, default=cp.L_DEFAULT, help="axial length (0.7907)")
    p.add_argument("--span-deg", type=float, default=cp.SPAN_DEFAULT_DEG,
                   help="hoop span [deg], clamp at 90 - span (15)")
    p.add_argument("--nel-axial", type=int, default=60, help="output intervals in x (60)")
    p.add_argument("--nel-hoop", type=int, default=60, help="output intervals in theta (60)")
    p.add_argument("--refine", type=int, default=1, help="FE elements per output interval (1)")
    p.add_argument("--grade", type=int, default=None,
                   help="hoop grading levels at the clamp (default: auto, smallest element "
                   ">= grade-min-rel * h); 0 = uniform")
    p.add_argument("--grade-min-rel", type=float, default=GRADE_MIN_REL,
                   help="auto grading: smallest clamp element / h (%g)" % GRADE_MIN_REL)
    p.add_argument("--ratio", type=float, default=0.5, help="grading ratio (0.5)")
    p.add_argument("--layers", type=int, default=4, help="elements through the thickness, "
                   "even (4)")
    p.add_argument("--elem", default="C3D20R", choices=["C3D20R", "C3D20"])
    p.add_argument("--E", type=float, default=cp.E_DEFAULT)
    p.add_argument("--nu", type=float, default=cp.NU_DEFAULT)
    p.add_argument("--out", help="CSV to write (the shell tool's format)")
    p.add_argument("--compare", help="shell reference CSV to compare with")
    common.add_work_args(p)
    p.add_argument("--convergence", help="comma-separated entries NAX[xNHO][rREFINE]"
                   "[lLAYERS][gGRADE][e20]: mesh study against the last entry (with "
                   "--out: the last entry's CSV)")
    a = p.parse_args(argv)
    with common.work_dir(a, "panel_solid_ccx_") as base:
        if a.convergence:
            convergence(a, base)
            return 0
        res = solve(a.R, a.h, a.pz, a.nel_axial, a.nel_hoop, base, a.L,
                    math.radians(a.span_deg), a.E, a.nu, a.ccx, a.refine, a.grade,
                    a.ratio, a.layers, a.elem, a.grade_min_rel)
        report(res)
        if a.out:
            cp.write_csv(a.out, res)
            print(f"wrote {a.out}")
        if a.compare:
            compare(res, a.compare)
    return 0


if __name__ == "__main__":
    sys.exit(main())
