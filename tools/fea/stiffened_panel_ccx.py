#!/usr/bin/python3
r"""Independent CalculiX (ccx) reference for the two-stringer stiffened panel
(examples/03_stiffened_panel/two_stringers.yaml).

Geometry (SI units), every part h = 0.1 m, E = 200e9 Pa, nu = 0.3, linear static:
  * panel: cylinder of radius R = 2 about the x axis, X(x, theta) = (x, R cos theta,
    R sin theta), x in [0, L], L = 1.0472, theta in [75, 105] deg;
  * stringers: radial plates at theta_s = 85.1 and 94.9 deg (--stringers), x in [0, L],
    from the panel's mid-surface r = R outwards to r = R + H, H = 0.1057:
    X(x, t) = (x, (R + t) cos theta_s, (R + t) sin theta_s), t in [0, H].  Each stringer's
    base line (t = 0) is a corner line of the panel mesh: the two parts SHARE their nodes
    there (corner and mid-side); ccx ties the two fibres of a shared node together (a
    "knot", a welded joint: tools/fea/README.md, "T bracket");
  * all four panel edges clamped, the stringers' ends x = 0 and x = L clamped (*BOUNDARY
    DOFs 1-6 on the shell nodes);
  * uniform pressure p = -1e6 Pa on the panel, pdshell's sign: a positive pressure acts
    toward the outward normal n = (0, cos theta, sin theta), so -1e6 pushes inward.  Applied
    as consistent nodal forces f_a = p int N_a n dA of the S8 shape functions over each
    panel element (exact cylinder n dA = n R dtheta dx, 4 x 4 Gauss points); their sum is
    p R L (0, sin 105 - sin 75, cos 75 - cos 105) = (0, 0, -1.0841413e6) N, printed.

Model: the curved tool's S8 (full integration) with the plane-stress material "ps" (nu13 =
nu23 = 0 about each element's normal, read by ccx in the shell-local frame), on all parts:
curved_panel_ccx.py's README section shows that isotropic S8R is unreliable on a curved
panel (C3D20R's spurious mode) and isotropic S8 Poisson-locked; --elem S8R --material iso is
available as a cross-check.  The mesh: axial lines uniform (--nax elements), hoop lines
uniform within each of the segments between the panel edges and the stringers (about --nho
in all), stringer lines uniform in height (--nst).

Extraction: from the expanded 20-node bricks, by their .frd connectivity (common.
read_frd_elements; GraphiX order: bottom corners 1-4, top 5-8, bottom mid-edges 9-12,
through-thickness mid-edges 13-16, top mid-edges 17-20).  At each shell node of an element:
u_mid = the mean of the fibre's bottom and top nodes (also at corners: see extract), the fibre difference
D = u_top - u_bot and the fibre F = X_top - X_bot.  Each output point is evaluated in ITS
element with the S8 shape functions (so the knot's two fibres never mix):
  u = sum N_a u_mid_a (u_mid = (u_top + u_bot)/2),   r_perp = f x (sum N_a D_a) / |F|,  f = F/|F|  (F = sum N_a F_a),
the convention of the curved tool (a fibre point at distance zeta along f moves by
u + zeta (r x f); r_perp does not depend on the sign of f).  The drilling part r.n =
1/2 (du_2/ds_1 - du_1/ds_2) in the part's right-handed frame (e1, e2, n = e1 x e2) by
finite differences of u on the output grid (reference only: ccx has no drilling DOF):
panel (e1, e2) = (hoop, axial), n outward; stringer (e1, e2) = (x, radial), n = x x radial.

Output CSV (--out): header part,s,t,x,y,z,ux,uy,uz,rx,ry,rz, global axes.  part 0 = the
panel (s = x [m], t = theta [deg]), part k = stringer k in the order of --stringers (s = x
[m], t = height above the panel mid-surface [m]).  Each part is a tensor grid in (s, t),
sorted by t then s: by default the points of the PD case (150 axial cell centres, 150 hoop
cell centres, stringer rows t = k H/20, k = 0..19) plus the part's edges, so that the
accuracy script's bilinear interpolation is exact at the PD points.

Committed reference (tools/fea/README.md, "Stiffened panel"):
    /usr/bin/python3 tools/fea/stiffened_panel_ccx.py --nax 120 --nho 120 --nst 16 \
        --out tests/reference/stiffened_panel_ccx.csv
Mesh study (entries NAXxNHOxNST; differences against the last entry at the output points;
with --out, the CSV of the last entry: the committed file came from this command):
    /usr/bin/python3 tools/fea/stiffened_panel_ccx.py --convergence 60x60x8,90x90x12,120x120x16 \
        --out tests/reference/stiffened_panel_ccx.csv
"""

import argparse
import math
import os
import re
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

E_DEFAULT = 200e9
NU_DEFAULT = 0.3
R_DEFAULT = 2.0
L_DEFAULT = 1.0472
H_DEFAULT = 0.1
HS_DEFAULT = 0.1057
THETA_DEFAULT = (75.0, 105.0)
STRINGERS_DEFAULT = (85.1, 94.9)
P_DEFAULT = -1.0e6
NAMES = ["ux", "uy", "uz", "rx", "ry", "rz"]


def lattice(c):
    c = np.asarray(c, float)
    out = np.empty(2 * len(c) - 1)
    out[0::2] = c
    out[1::2] = 0.5 * (c[1:] + c[:-1])
    return out


def hoop_lines(th0, th1, stringers, n):
    """Corner angles [rad]: uniform within each segment between the edges and the
    stringers, about n elements in all (at least 1 per segment)."""
    cuts = [th0] + sorted(stringers) + [th1]
    out = [th0]
    for a, b in zip(cuts[:-1], cuts[1:]):
        k = max(1, int(round(n * (b - a) / (th1 - th0))))
        out += list(a + (b - a) * np.arange(1, k + 1) / k)
        out[-1] = b
    return np.array(out)


def s8_shape(xi, eta, xa, ea):
    """Serendipity S8 shape function of the node at natural (xa, ea) in {-1, 0, 1}^2."""
    if xa != 0 and ea != 0:
        return 0.25 * (1 + xa * xi) * (1 + ea * eta) * (xa * xi + ea * eta - 1)
    if xa == 0:
        return 0.5 * (1 - xi * xi) * (1 + ea * eta)
    return 0.5 * (1 + xa * xi) * (1 - eta * eta)


class StiffenedMesh:
    """Panel lattice (i, j): x = xl[i], theta = tl[j]; stringer k lattice (i, m):
    x = xl[i], t = zl[m], with m = 0 the panel node (i, js[k]).  Lattice points with both
    indices odd are element centres (no node).  Node numbers: panel j*ni + i + 1; stringer k,
    m >= 1: ni*nj + k*ni*(nm - 1) + (m - 1)*ni + i + 1."""

    def __init__(self, xc, tc, zc, R, stringers_rad):
        self.xc, self.tc, self.zc = (np.asarray(v, float) for v in (xc, tc, zc))
        self.R = R
        self.xl, self.tl, self.zl = lattice(self.xc), lattice(self.tc), lattice(self.zc)
        self.ni, self.nj, self.nm = len(self.xl), len(self.tl), len(self.zl)
        self.ths = list(stringers_rad)
        self.js = []
        for th in self.ths:
            j = int(np.argmin(np.abs(self.tl - th)))
            if abs(self.tl[j] - th) > 1e-12 or j % 2:
                raise ValueError("a stringer angle must be a corner line of the panel mesh")
            self.js.append(j)

    def pid(self, i, j):
        return j * self.ni + i + 1

    def sid(self, k, i, m):
        if m == 0:
            return self.pid(i, self.js[k])
        return self.ni * self.nj + k * self.ni * (self.nm - 1) + (m - 1) * self.ni + i + 1

    def ppos(self, i, j):
        th = self.tl[j]
        return self.xl[i], self.R * math.cos(th), self.R * math.sin(th)

    def spos(self, k, i, m):
        th, r = self.ths[k], self.R + self.zl[m]
        return self.xl[i], r * math.cos(th), r * math.sin(th)

    def nodes(self):
        for j in range(self.nj):
            for i in range(self.ni):
                if i % 2 and j % 2:
                    continue
                yield self.pid(i, j), self.ppos(i, j)
        for k in range(len(self.ths)):
            for m in range(1, self.nm):
                for i in range(self.ni):
                    if i % 2 and m % 2:
                        continue
                    yield self.sid(k, i, m), self.spos(k, i, m)

    def elements(self):
        """(id, part, (a, b), [8 node ids], [8 natural (xi, eta)]).  part 0 = panel with xi
        along x, eta along theta; part k + 1 = stringer k with xi along x, eta along t."""
        e = 0
        nat = [(-1, -1), (-1, 1), (1, 1), (1, -1), (-1, 0), (0, 1), (1, 0), (0, -1)]
        for b in range(len(self.tc) - 1):
            for a in range(len(self.xc) - 1):
                e += 1
                i, j, n = 2 * a, 2 * b, self.pid
                # the curved tool's order: (x_i, t_j) -> (x_i, t_j+1) -> (x_i+1, t_j+1) ->
                # (x_i+1, t_j): ccx's normal = the outward one
                yield e, 0, (a, b), [n(i, j), n(i, j + 2), n(i + 2, j + 2), n(i + 2, j),
                                     n(i, j + 1), n(i + 1, j + 2), n(i + 2, j + 1), n(i + 1, j)], nat
        nat_s = [(-1, -1), (1, -1), (1, 1), (-1, 1), (0, -1), (1, 0), (0, 1), (-1, 0)]
        for k in range(len(self.ths)):
            for c in range(len(self.zc) - 1):
                for a in range(len(self.xc) - 1):
                    e += 1
                    i, m = 2 * a, 2 * c
                    n = lambda ii, mm: self.sid(k, ii, mm)
                    # counter-clockwise in (x, t): normal x^ x e_radial, pdshell's axis1 x axis2
                    yield e, k + 1, (a, c), [n(i, m), n(i + 2, m), n(i + 2, m + 2), n(i, m + 2),
                                             n(i + 1, m), n(i + 2, m + 1), n(i + 1, m + 2),
                                             n(i, m + 1)], nat_s

    def clamp_nodes(self):
        ids = set()
        for i in range(self.ni):
            ids.add(self.pid(i, 0))
            ids.add(self.pid(i, self.nj - 1))
        for j in range(self.nj):
            ids.add(self.pid(0, j))
            ids.add(self.pid(self.ni - 1, j))
        for k in range(len(self.ths)):
            for m in range(self.nm):
                ids.add(self.sid(k, 0, m))
                ids.add(self.sid(k, self.ni - 1, m))
        return sorted(ids)


def pressure_loads(mesh, p, ngauss=4):
    """{panel node: (fx, fy, fz)} = p int N_a n dA over every panel element (exact
    cylinder: n dA = (0, cos th, sin th) R dth dx, th linear in eta within an element)."""
    g, w = np.polynomial.legendre.leggauss(ngauss)
    out = {}
    for e, part, (a, b), ids, nat in mesh.elements():
        if part:
            continue
        x0, x1 = mesh.xc[a], mesh.xc[a + 1]
        t0, t1 = mesh.tc[b], mesh.tc[b + 1]
        for xi, wx in zip(g, w):
            for eta, we in zip(g, w):
                th = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * eta
                dA = mesh.R * 0.25 * (x1 - x0) * (t1 - t0) * wx * we
                nv = np.array([0.0, math.cos(th), math.sin(th)])
                for nid, (xa, ea) in zip(ids, nat):
                    f = p * s8_shape(xi, eta, xa, ea) * dA * nv
                    out[nid] = out.get(nid, np.zeros(3)) + f
    return out


def write_deck(path, mesh, h, loads, E, nu, elem="S8", material="ps"):
    out = [f"** stiffened_panel_ccx.py: cylindrical panel R={mesh.R} with "
           f"{len(mesh.ths)} radial stringers, {elem}, material {material}",
           f"** FE {len(mesh.xc) - 1} x {len(mesh.tc) - 1} panel + {len(mesh.ths)} x "
           f"{len(mesh.xc) - 1} x {len(mesh.zc) - 1} stringer elements, h={h} E={E} nu={nu}",
           "*NODE, NSET=NALL"]
    for n, (x, y, z) in sorted(mesh.nodes()):
        out.append(f"{n}, {x:.15g}, {y:.15g}, {z:.15g}")
    for part in range(len(mesh.ths) + 1):
        out.append(f"*ELEMENT, TYPE={elem}, ELSET=P{part}")
        for e, pt, _, ids, _ in mesh.elements():
            if pt == part:
                out.append(f"{e}, " + ", ".join(str(k) for k in ids))
    out.append("*ELSET, ELSET=EALL")
    out.append(", ".join(f"P{k}" for k in range(len(mesh.ths) + 1)))
    out.append("*NSET, NSET=CLAMP")
    out.extend(str(n) for n in mesh.clamp_nodes())
    out.append("*MATERIAL, NAME=MAT")
    out.extend(common.material_lines(E, nu, material))
    out.append("*SHELL SECTION, ELSET=EALL, MATERIAL=MAT")
    out.append(f"{h:.15g}")
    out.append("*STEP")
    out.append("*STATIC")
    out.append("*BOUNDARY")
    out.append("CLAMP, 1, 6, 0.0")
    out.append("*CLOAD")
    fmax = max(np.abs(f).max() for f in loads.values())
    for n in sorted(loads):
        for d in range(3):
            # at most 12 digits (t_bracket_ccx.py: longer fields are misread by ccx 2.20)
            if abs(loads[n][d]) > 1e-12 * fmax:
                out.append(f"{n}, {d + 1}, {loads[n][d]:.12g}")
    out.append("*NODE OUTPUT, OUTPUT=3D")
    out.append("U, RF")
    out.append("*END STEP")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def extract(mesh, coords, disp, elements):
    """Per element: arrays [8, 3] of u_mid, D = u_top - u_bot, F = X_top - X_bot at its 8
    shell nodes (input order), from the expanded brick of the same number."""
    per = {}
    dev = 0.0
    pos = dict(mesh.nodes())
    for e, part, ab, ids, nat in mesh.elements():
        typ, en = elements[e]
        if typ != 4:
            raise RuntimeError(f"element {e}: expanded type {typ}, expected a 20-node brick")
        bot = en[0:4] + en[8:12]
        top = en[4:8] + en[16:20]
        # u = the fibre's mean (u_top + u_bot)/2 at every node, not the corner's middle node:
        # the nodal forces of the pressure act on the middle node and pinch the fibre there by
        # about p h / E (5e-7 m here, 1e-2 of un), a mesh-dependent local thickness change a
        # shell model has not (README, "Stiffened panel")
        U = np.array([0.5 * (np.array(disp[t]) + np.array(disp[b])) for b, t in zip(bot, top)], float)
        D = np.array([np.array(disp[t]) - np.array(disp[b]) for b, t in zip(bot, top)], float)
        F = np.array([np.array(coords[t]) - np.array(coords[b]) for b, t in zip(bot, top)], float)
        per[e] = (U, D, F)
        if e % 97 == 1:   # geometric check of the connectivity reading
            for s in range(4):
                dev = max(dev, float(np.abs(np.array(coords[en[12 + s]]) - pos[ids[s]]).max()))
            for s in range(8):
                mid = 0.5 * (np.array(coords[bot[s]]) + np.array(coords[top[s]]))
                dev = max(dev, float(np.abs(mid - pos[ids[s]]).max()))
    if dev > 1e-9:
        raise RuntimeError(f"expanded brick geometry not as expected (deviation {dev:.3e})")
    return per


def output_grids(a, R, th0, th1, stringers, L, Hs):
    """Per part: (s values, t values); the PD points plus the edges (see the docstring)."""
    xs = np.concatenate([[0.0], (np.arange(a.out_nax) + 0.5) * L / a.out_nax, [L]])
    ths = np.concatenate([[th0], th0 + (np.arange(a.out_nho) + 0.5) * (th1 - th0) / a.out_nho, [th1]])
    ts = np.arange(a.out_nst + 1) * Hs / a.out_nst
    return [(xs, np.degrees(ths))] + [(xs, ts) for _ in stringers]


def evaluate(mesh, per, part, s, t, h):
    """u, r_perp (global) at the tensor grid (s, t) of one part: [len(t), len(s), 3]."""
    X = np.zeros((len(t), len(s), 3))
    U = np.zeros_like(X)
    Rp = np.zeros_like(X)
    nel_x = len(mesh.xc) - 1
    if part == 0:
        tcoord, tlines, base = np.radians(t), mesh.tc, 0
    else:
        tcoord, tlines = t, mesh.zc
        base = (len(mesh.tc) - 1) * nel_x + (part - 1) * (len(mesh.zc) - 1) * nel_x
    nat = ([(-1, -1), (-1, 1), (1, 1), (1, -1), (-1, 0), (0, 1), (1, 0), (0, -1)] if part == 0 else
           [(-1, -1), (1, -1), (1, 1), (-1, 1), (0, -1), (1, 0), (0, 1), (-1, 0)])
    for jb, tv in enumerate(tcoord):
        b = min(max(int(np.searchsorted(tlines, tv, side="right")) - 1, 0), len(tlines) - 2)
        eta = 2 * (tv - tlines[b]) / (tlines[b + 1] - tlines[b]) - 1
        for ia, sv in enumerate(s):
            a_ = min(max(int(np.searchsorted(mesh.xc, sv, side="right")) - 1, 0), nel_x - 1)
            xi = 2 * (sv - mesh.xc[a_]) / (mesh.xc[a_ + 1] - mesh.xc[a_]) - 1
            e = base + b * nel_x + a_ + 1
            Ue, De, Fe = per[e]
            N = np.array([s8_shape(xi, eta, xa, ea) for xa, ea in nat])
            u, d, f = N @ Ue, N @ De, N @ Fe
            hf = np.linalg.norm(f)
            U[jb, ia] = u
            Rp[jb, ia] = np.cross(f / hf, d) / hf
            if part == 0:
                X[jb, ia] = (sv, mesh.R * math.cos(tv), mesh.R * math.sin(tv))
            else:
                th = mesh.ths[part - 1]
                X[jb, ia] = (sv, (mesh.R + tv) * math.cos(th), (mesh.R + tv) * math.sin(th))
    return X, U, Rp


def frame(mesh, part, t):
    """Unit vectors e1, e2, n (right-handed, n = e1 x e2) and the arc-length coordinate of
    t for the drilling rotation: panel (hoop, axial, outward), stringer (x, radial, x x radial)."""
    if part == 0:
        th = np.radians(t)[:, None]
        e1 = np.stack([0 * th, -np.sin(th), np.cos(th)], -1)
        e2 = np.stack([1 + 0 * th, 0 * th, 0 * th], -1)
        n = np.stack([0 * th, np.cos(th), np.sin(th)], -1)
        return e1, e2, n, mesh.R * np.radians(t)
    th = mesh.ths[part - 1]
    er = np.array([0.0, math.cos(th), math.sin(th)])
    ex = np.array([1.0, 0.0, 0.0])
    return ex[None, None], er[None, None], np.cross(ex, er)[None, None], np.asarray(t)


def drilling(mesh, part, s, t, U):
    """r.n = 1/2 (du_2/ds_1 - du_1/ds_2) on the output grid (second-order differences)."""
    e1, e2, n, tarc = frame(mesh, part, t)
    u1 = (U * e1).sum(-1)
    u2 = (U * e2).sum(-1)
    if part == 0:   # 1 = hoop (axis 0 of the grid, along t), 2 = axial (axis 1, along s)
        du2_ds1 = np.gradient(u2, tarc, axis=0, edge_order=2)
        du1_ds2 = np.gradient(u1, s, axis=1, edge_order=2)
    else:           # 1 = x (along s, axis 1), 2 = radial (along t, axis 0)
        du2_ds1 = np.gradient(u2, s, axis=1, edge_order=2)
        du1_ds2 = np.gradient(u1, tarc, axis=0, edge_order=2)
    return 0.5 * (du2_ds1 - du1_ds2), np.broadcast_to(n, U.shape)


def solve(a, workdir, nax, nho, nst, job="stiffened_panel"):
    th0, th1 = (math.radians(v) for v in a.theta)
    ths = [math.radians(v) for v in a.stringers]
    xc = common.graded_axis(nax, a.L, 0, 0)
    tc = hoop_lines(th0, th1, ths, nho)
    zc = common.graded_axis(nst, a.Hs, 0, 0)
    mesh = StiffenedMesh(xc, tc, zc, a.R, ths)
    loads = pressure_loads(mesh, a.p)
    total = sum(loads.values())
    write_deck(os.path.join(workdir, job + ".inp"), mesh, a.h, loads, a.E, a.nu, a.elem, a.material)
    dt = common.run_ccx(workdir, job, a.ccx)
    frd = os.path.join(workdir, job + ".frd")
    coords, blocks = common.read_frd_blocks(frd)
    elements = common.read_frd_elements(frd)
    per = extract(mesh, coords, blocks["DISP"], elements)
    parts = []
    for part, (s, t) in enumerate(output_grids(a, a.R, th0, th1, ths, a.L, a.Hs)):
        X, U, Rp = evaluate(mesh, per, part, s, t, a.h)
        rn, n = drilling(mesh, part, s, t, U)
        parts.append(dict(s=s, t=t, X=X, U=U, r=Rp + rn[..., None] * n, r_perp=Rp, rn=rn))
    # the loads as the deck states them (read back: ccx misreads over-long fields, see
    # write_deck), and their part on the unsupported nodes.  ccx's own nodal forces RF are
    # not used: with the clamps' mean-rotation MPCs and the knots their sum over all nodes
    # is not zero (1.1e5 N on a 20 x 20 mesh), so they do not give the reaction here.
    deck = np.zeros(3)
    in_cload = False
    for line in open(os.path.join(workdir, job + ".inp")):
        if line.startswith("*"):
            in_cload = line.strip().upper() == "*CLOAD"
            continue
        if in_cload:
            n, d, v = line.split(",")
            deck[int(d) - 1] += float(v)
    clamp = set(mesh.clamp_nodes())
    applied_free = sum((f for nid, f in loads.items() if nid not in clamp), np.zeros(3))
    n_el = sum(1 for _ in mesh.elements())
    return dict(mesh=mesh, parts=parts, time=dt, total=total, applied_free=applied_free,
                deck=deck, n_el=n_el, nax=nax, nho=len(tc) - 1, nst=nst)


def write_csv(path, res):
    rows = []
    for part, P in enumerate(res["parts"]):
        for jb, tv in enumerate(P["t"]):
            for ia, sv in enumerate(P["s"]):
                rows.append(((part, sv, tv) + tuple(P["X"][jb, ia]),
                             tuple(P["U"][jb, ia]) + tuple(P["r"][jb, ia])))
    common.write_table(path, ["part", "s", "t", "x", "y", "z"] + NAMES, rows)


def local(P, part, mesh):
    """Local components (u1, u2, un, r1, r2, rn) of a part: panel (axial, hoop, outward
    normal), stringer (x, radial, x x radial)."""
    if part == 0:
        th = np.radians(P["t"])[:, None]
        e = [np.stack([1 + 0 * th, 0 * th, 0 * th], -1), np.stack([0 * th, -np.sin(th), np.cos(th)], -1),
             np.stack([0 * th, np.cos(th), np.sin(th)], -1)]
    else:
        e1, e2, n, _ = frame(mesh, part, P["t"])
        e = [e1, e2, n]
    return np.stack([(P["U"] * v).sum(-1) for v in e] + [(P["r"] * v).sum(-1) for v in e], -1)


def report(res, a):
    mesh = res["mesh"]
    print(f"FE mesh: panel {res['nax']} x {res['nho']} + {len(mesh.ths)} stringers {res['nax']} x "
          f"{res['nst']} = {res['n_el']} {a.elem} ({a.material}); ccx {res['time']:.1f} s")
    th0, th1 = (math.radians(v) for v in a.theta)
    exact = a.p * a.R * a.L * np.array([0.0, math.sin(th1) - math.sin(th0), math.cos(th0) - math.cos(th1)])
    print(f"  applied pressure resultant sum f = {res['total']} N (p R L int n dtheta = {exact} N; "
          f"p x area = {a.p * a.R * (th1 - th0) * a.L:.7e} N along the normals)")
    print(f"  *CLOAD of the deck read back: {res['deck']} N; on the unsupported nodes "
          f"{res['applied_free']} N (the rest acts on clamped nodes)")
    P = res["parts"][0]
    jc = int(np.argmin(np.abs(P["t"] - 90.0)))
    ic = int(np.argmin(np.abs(P["s"] - a.L / 2)))
    print(f"  panel at (x, theta) = ({P['s'][ic]:.6g}, {P['t'][jc]:.6g} deg): u = {P['U'][jc, ic]}, "
          f"r = {P['r'][jc, ic]}")
    for part in range(len(res["parts"])):
        Lc = local(res["parts"][part], part, mesh)
        print(f"  part {part}: max|local component| " +
              "  ".join(f"{k} {np.abs(Lc[..., i]).max():.4e}" for i, k in
                        enumerate(["u1", "u2", "un", "r1", "r2", "rn"])))
    # symmetry about the crown (theta -> 180 - theta): uy and the rotations' y-z parts
    U = P["U"]
    print(f"  symmetry about theta = 90: max|uz(th) - uz(180 - th)| / max|uz| = "
          f"{np.abs(U[..., 2] - U[::-1, :, 2]).max() / np.abs(U[..., 2]).max():.2e}, "
          f"max|uy(th) + uy(180 - th)| / max|uy| = {np.abs(U[..., 1] + U[::-1, :, 1]).max() / np.abs(U[..., 1]).max():.2e}")


def parse_entry(s):
    m = re.fullmatch(r"(\d+)x(\d+)x(\d+)", s.strip())
    if not m:
        raise SystemExit(f"bad --convergence entry {s!r}: NAXxNHOxNST")
    return tuple(int(v) for v in m.groups())


def convergence(a, base):
    entries = [parse_entry(s) for s in a.convergence.split(",")]
    results = []
    for nax, nho, nst in entries:
        wd = os.path.join(base, f"m{nax}x{nho}x{nst}")
        os.makedirs(wd, exist_ok=True)
        res = solve(a, wd, nax, nho, nst)
        report(res, a)
        results.append(res)
        shutil.rmtree(wd, ignore_errors=True)
    ref = results[-1]
    if a.out:   # the CSV of the last (finest) entry
        write_csv(a.out, ref)
        print(f"wrote {a.out}")
    comps = ["u1", "u2", "un", "r1", "r2", "rn"]
    print(f"\nrelative L2 differences of the local components at the output points, against "
          f"{entries[-1][0]}x{entries[-1][1]}x{entries[-1][2]} (panel: axial, hoop, normal; "
          "stringers: x, radial, x x radial; both stringers together):")
    print("| mesh | elements | part | " + " | ".join(comps) + " |")
    print("|---|---|---|" + "---|" * len(comps))
    for (nax, nho, nst), res in zip(entries[:-1], results[:-1]):
        for lab, parts in (("panel", [0]), ("stringers", list(range(1, len(res["parts"]))))):
            A = np.concatenate([local(res["parts"][p], p, res["mesh"]).reshape(-1, 6) for p in parts])
            B = np.concatenate([local(ref["parts"][p], p, ref["mesh"]).reshape(-1, 6) for p in parts])
            d = [np.linalg.norm(A[:, k] - B[:, k]) / np.linalg.norm(B[:, k]) for k in range(6)]
            print(f"| {nax}x{nho}x{nst} | {res['n_el']} | {lab} | " + " | ".join(f"{v:.1e}" for v in d) + " |")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--R", type=float, default=R_DEFAULT, help="panel radius (2)")
    p.add_argument("--L", type=float, default=L_DEFAULT, help="axial length (1.0472)")
    p.add_argument("--theta", type=float, nargs=2, default=THETA_DEFAULT, help="panel angles [deg] (75 105)")
    p.add_argument("--stringers", type=float, nargs="+", default=STRINGERS_DEFAULT,
                   help="stringer angles [deg] (85.1 94.9)")
    p.add_argument("--Hs", type=float, default=HS_DEFAULT, help="stringer height (0.1057)")
    p.add_argument("--h", type=float, default=H_DEFAULT, help="thickness of every part (0.1)")
    p.add_argument("--p", type=float, default=P_DEFAULT,
                   help="pressure [Pa], positive toward the outward normal (-1e6: inward)")
    p.add_argument("--E", type=float, default=E_DEFAULT)
    p.add_argument("--nu", type=float, default=NU_DEFAULT)
    p.add_argument("--nax", type=int, default=120, help="axial elements (120)")
    p.add_argument("--nho", type=int, default=120, help="hoop elements, about (120)")
    p.add_argument("--nst", type=int, default=16, help="stringer elements in height (16)")
    p.add_argument("--out-nax", type=int, default=150, help="output: axial cell centres (150, the PD grid)")
    p.add_argument("--out-nho", type=int, default=150, help="output: hoop cell centres (150)")
    p.add_argument("--out-nst", type=int, default=20, help="output: stringer rows t = k Hs/N (20)")
    p.add_argument("--elem", choices=("S8", "S8R"), default="S8")
    p.add_argument("--material", choices=("ps", "iso"), default="ps")
    p.add_argument("--out", help="CSV to write (part,s,t,x,y,z,ux..rz)")
    common.add_work_args(p)
    p.add_argument("--convergence", help="mesh study, entries NAXxNHOxNST (with --out: the last entry's CSV)")
    a = p.parse_args(argv)
    with common.work_dir(a, "stiffened_panel_ccx_") as base:
        if a.convergence:
            convergence(a, base)
            return 0
        res = solve(a, base, a.nax, a.nho, a.nst)
        report(res, a)
        if a.out:
            write_csv(a.out, res)
            print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
