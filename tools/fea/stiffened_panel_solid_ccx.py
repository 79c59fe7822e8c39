#!/usr/bin/python3
r"""3-D solid CalculiX (ccx) model of the two-stringer stiffened panel
(examples/03_stiffened_panel/two_stringers.yaml), to measure how far the S8 shell reference
tests/reference/stiffened_panel_ccx.csv (stiffened_panel_ccx.py: S8 shells joined by ccx
knots) is from 3-D elasticity, as flat_shell_solid_ccx.py and curved_panel_solid_ccx.py do for
the plates and the curved panels.

Geometry (SI units), E = 200e9 Pa, nu = 0.3 isotropic (*ELASTIC), linear static:
  * panel: the cylinder shell R - h/2 <= r <= R + h/2 about the x axis, R = 2, h = 0.1,
    x in [0, L = 1.0472], theta in [75, 105] deg;
  * stringers: two flat plates of thickness h centred on the radial planes theta_s = 85.1 and
    94.9 deg: lateral faces the planes sigma = +-h/2 (sigma = X . e3, e3 = x^ x e_r(theta_s),
    parallel to the stringer's mid-plane, not radial), bottom on the panel's outer surface
    r = R + h/2, top the plane rho = X . e_r(theta_s) = R + Hs (Hs = 0.1057: the shell
    stringer's height above the panel mid-surface), x in [0, L];
  * clamp: every node of the panel's four edge faces (x = 0, L; theta = 75, 105 deg; the whole
    thickness) and of the stringers' end faces (x = 0, L) fixed in x, y, z (the welded clamp
    of the other solid tools);
  * load: the shell case's 1 MPa pushing inward on the mid-surface area R dtheta dx, applied
    on the panel's inner face r = R - h/2 (uncovered everywhere) as the traction
    -1e6 R/(R - h/2) e_r, so that the resultant is the shell's (0, 0, -1.0841412e6) N;
    consistent nodal forces f_a = int N_a t dA of the 8-node faces on the exact cylinder
    (4 x 4 Gauss points), *CLOAD; the sum is printed, and ccx's reaction totals at the clamp.

Mesh: C3D20R (--elem C3D20 for full integration), conforming.  Panel lattice (theta, x, r):
hoop lines uniform in theta within each segment between the edges and the stringer
footprints (about --nho elements in all), inside a footprint at theta_s + atan2(s,
sqrt((R + h/2)^2 - s^2)) for the stringer's lateral node positions s (corner AND mid-side
lattice values), so that the panel's outer-surface nodes are the stringers' bottom nodes;
axial lines uniform (--nax, optional --grade levels at both ends, also on the hoop edges);
--layers uniform layers in r (even: r = R is a node plane).  Stringer lattice (s, x, eta):
--nlat elements across the thickness (uniform in s), --nst over the free height, eta in
[0, 1] with rho = rho_bot(s) + eta (R + Hs - rho_bot(s)), rho_bot(s) = sqrt((R + h/2)^2 - s^2).
Every node (mid-side ones included) lies on its true position.  The stringers' eta = 0
lattice nodes ARE the panel's outer nodes (explicit mapping, coordinates checked, and all
node coordinates checked unique after rounding to 1e-9 m).  The parameter orders (theta, x,
r) and (s, x, eta) are right-handed; the Jacobian determinant is checked at the centre of
every element.

Output (--out): a CSV in the format of tests/reference/stiffened_panel_ccx.csv (header
part,s,t,x,y,z,ux,uy,uz,rx,ry,rz, global axes), at the output points read from that file
(--points).  The solid is evaluated at arbitrary points: the element is located from the
structured parametrisation and the C3D20 map inverted by Newton; u = sum N_a u_a of the .frd
displacements.
  * panel (part 0): u at the mid-surface point (x, R, theta); r_perp = n x (u_top - u_bot)/h
    with top r = R + h/2, bottom R - h/2 at the same (x, theta) (curved solid tool);
  * stringer (parts 1, 2; s = x, t = height above the panel mid-surface along e_r(theta_s)):
    u at the mid-plane point (sigma = 0), r_perp = e3 x (u(+) - u(-))/h from the two lateral
    faces sigma = +-h/2 (for t < h/2 the points lie inside the panel material: sampled there
    just the same);
  * drilling r.n = 1/2 curl of the mid-surface field by finite differences on the output grid
    (stiffened_panel_ccx.drilling, the shell tool's definition).

Usage (numpy only, /usr/bin/python3):
    # mesh study (entries NAX[xNHO][sNST][lLAYERS][wNLAT][gGRADE][e20]; differences against the
    # last entry at the output points; with --out the last entry's CSV)
    # the committed reference (tools/fea/README.md): 60g6 = 60 axial elements, 6 grading levels
    /usr/bin/python3 tools/fea/stiffened_panel_solid_ccx.py --convergence 30g3,30g6,45g6,60g3,60g6 \
        --compare tests/reference/stiffened_panel_ccx.csv \
        --out tests/reference/stiffened_panel_solid_ccx.csv
It imports, unchanged: common (ccx driver, .frd reader, reaction totals, CSV writer),
curved_panel_ccx (the C3D20 node order _HEX20), stiffened_panel_ccx (drilling, local,
s8_shape, the defaults) and, for --compare, tools/accuracy.py (errors_stiffened).
"""

import argparse
import math
import os
import re
import resource
import sys
import types

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import common  # noqa: E402
import curved_panel_ccx as cp  # noqa: E402
import stiffened_panel_ccx as sp  # noqa: E402

NAMES = ["u1", "u2", "un", "r1", "r2", "rn"]
HEX = cp._HEX20.astype(int)          # C3D20 node order, natural coordinates in {-1, 0, 1}
POINTS_DEFAULT = os.path.join(HERE, "..", "..", "tests", "reference", "stiffened_panel_ccx.csv")


# --------------------------------------------------------------------------- shape functions
def hex20(xi):
    """N [P, 20] and dN/dxi [P, 20, 3] of the serendipity brick at xi [P, 3]."""
    x, y, z = xi[:, 0:1], xi[:, 1:2], xi[:, 2:3]
    a, b, c = HEX[:, 0][None], HEX[:, 1][None], HEX[:, 2][None]
    fx, fy, fz = 1 + a * x, 1 + b * y, 1 + c * z
    corner = (a != 0) & (b != 0) & (c != 0)
    s = a * x + b * y + c * z - 2
    N = np.where(corner, 0.125 * fx * fy * fz * s, 0.0)
    dx = np.where(corner, 0.125 * (a * fy * fz * s + fx * fy * fz * a), 0.0)
    dy = np.where(corner, 0.125 * (b * fx * fz * s + fx * fy * fz * b), 0.0)
    dz = np.where(corner, 0.125 * (c * fx * fy * s + fx * fy * fz * c), 0.0)
    gx, gy, gz = 1 - x * x, 1 - y * y, 1 - z * z
    m = a == 0
    N = np.where(m, 0.25 * gx * fy * fz, N)
    dx = np.where(m, 0.25 * (-2 * x) * fy * fz, dx)
    dy = np.where(m, 0.25 * gx * b * fz, dy)
    dz = np.where(m, 0.25 * gx * fy * c, dz)
    m = b == 0
    N = np.where(m, 0.25 * fx * gy * fz, N)
    dx = np.where(m, 0.25 * a * gy * fz, dx)
    dy = np.where(m, 0.25 * fx * (-2 * y) * fz, dy)
    dz = np.where(m, 0.25 * fx * gy * c, dz)
    m = c == 0
    N = np.where(m, 0.25 * fx * fy * gz, N)
    dx = np.where(m, 0.25 * a * fy * gz, dx)
    dy = np.where(m, 0.25 * fx * b * gz, dy)
    dz = np.where(m, 0.25 * fx * fy * (-2 * z), dz)
    return N, np.stack([dx, dy, dz], -1)


def lattice_mid(c):
    c = np.asarray(c, float)
    out = np.empty(2 * len(c) - 1)
    out[0::2] = c
    out[1::2] = 0.5 * (c[1:] + c[:-1])
    return out


def node_ids(shape, start):
    """Ids of the lattice points with at most one odd index (serendipity), numbered from
    start in lattice order; 0 elsewhere."""
    I = np.indices(shape)
    valid = (I % 2).sum(0) <= 1
    ids = np.zeros(shape, np.int64)
    ids[valid] = np.arange(start, start + valid.sum())
    return ids


def connectivity(ids):
    """[n1e, n2e, n3e, 20] node ids of the bricks of a lattice (C3D20 order)."""
    n1, n2, n3 = ((s - 1) // 2 for s in ids.shape)
    A, B, C = np.meshgrid(np.arange(n1), np.arange(n2), np.arange(n3), indexing="ij")
    out = np.empty((n1, n2, n3, 20), np.int64)
    for q, (o1, o2, o3) in enumerate(HEX):
        out[..., q] = ids[2 * A + 1 + o1, 2 * B + 1 + o2, 2 * C + 1 + o3]
    return out


# --------------------------------------------------------------------------- mesh
class StiffenedSolidMesh:
    def __init__(self, a, nax, nho, nst, layers, nlat, grade):
        if layers % 2:
            raise ValueError("layers must be even (r = R is a node plane)")
        R, h, self.R, self.h, self.L, self.Hs = a.R, a.h, a.R, a.h, a.L, a.Hs
        self.Ro, self.Ri = R + h / 2, R - h / 2
        self.Rt = R + a.Hs
        th0, th1 = (math.radians(v) for v in a.theta)
        self.th0, self.th1 = th0, th1
        self.ths = [math.radians(v) for v in a.stringers]
        # stringer lateral lattice s (corner + mid-side), footprint half angle
        self.sl = np.linspace(-h / 2, h / 2, 2 * nlat + 1)
        self.sl[nlat] = 0.0
        foot = [t + np.arctan2(self.sl, np.sqrt(self.Ro ** 2 - self.sl ** 2)) for t in self.ths]
        # panel hoop lattice: segments between edges and footprints, footprints
        cuts = [th0] + [f for F in foot for f in (F[0], F[-1])] + [th1]
        span = th1 - th0
        tl = [np.array([th0])]
        self.jfoot = []
        for k in range(len(self.ths) + 1):
            lo, hi = cuts[2 * k], cuts[2 * k + 1]
            n = max(1, int(round(nho * (hi - lo) / span)))
            corners = lo + common.graded_axis(n, hi - lo, grade if k == 0 else 0,
                                              grade if k == len(self.ths) else 0)
            corners[0], corners[-1] = lo, hi
            tl.append(lattice_mid(corners)[1:])
            if k < len(self.ths):
                self.jfoot.append(sum(len(v) for v in tl) - 1)
                tl.append(foot[k][1:])
        self.tl = np.concatenate(tl)
        for k, j in enumerate(self.jfoot):
            assert np.allclose(self.tl[j:j + len(self.sl)], foot[k], atol=0, rtol=0)
        self.tc = self.tl[0::2]
        self.xc = common.graded_axis(nax, a.L, grade, grade)
        self.xl = lattice_mid(self.xc)
        self.rl = np.linspace(self.Ri, self.Ro, 2 * layers + 1)
        self.rl[layers] = R
        self.rc = self.rl[0::2]
        self.el = np.linspace(0.0, 1.0, 2 * nst + 1)
        self.ec = self.el[0::2]
        self.sc = self.sl[0::2]
        # panel nodes
        self.pid = node_ids((len(self.tl), len(self.xl), len(self.rl)), 1)
        npan = int(self.pid.max())
        T, X, Rr = np.meshgrid(self.tl, self.xl, self.rl, indexing="ij")
        m = self.pid > 0
        self.coords = np.zeros((npan + 1, 3))
        self.coords[self.pid[m]] = np.stack([X[m], Rr[m] * np.cos(T[m]), Rr[m] * np.sin(T[m])], -1)
        # stringer nodes: eta = 0 are panel outer nodes
        self.sid = []
        nxt = npan + 1
        extra = []
        for k, th in enumerate(self.ths):
            ids = node_ids((len(self.sl), len(self.xl), len(self.el)), 0)
            valid = ids >= 0
            valid &= (np.indices(ids.shape) % 2).sum(0) <= 1
            ids[:] = 0
            up = valid.copy()
            up[:, :, 0] = False
            ids[up] = np.arange(nxt, nxt + up.sum())
            nxt += up.sum()
            base = self.pid[self.jfoot[k]:self.jfoot[k] + len(self.sl), :, -1]
            ids[:, :, 0] = np.where(valid[:, :, 0], base, 0)
            self.sid.append(ids)
            S, Xs, Et = np.meshgrid(self.sl, self.xl, self.el, indexing="ij")
            P = self.spos(k, S, Xs, Et)
            extra.append((ids[up], P[up]))
            # the shared nodes: the stringer's own map must give the panel's coordinates
            dev = np.abs(P[:, :, 0][valid[:, :, 0]] - self.coords[ids[:, :, 0][valid[:, :, 0]]]).max()
            if dev > 1e-12:
                raise RuntimeError(f"stringer {k}: bottom nodes off the panel's by {dev:.3e} m")
        self.coords = np.concatenate([self.coords, np.zeros((nxt - npan - 1, 3))])
        for ids, P in extra:
            self.coords[ids] = P
        self.nnode = nxt - 1
        key = np.round(self.coords[1:] * 1e9).astype(np.int64)
        if len(np.unique(key, axis=0)) != self.nnode:
            raise RuntimeError("duplicate node coordinates")
        self.pconn = connectivity(self.pid)
        self.sconn = [connectivity(ids) for ids in self.sid]
        self.nax, self.nho, self.nst, self.layers, self.nlat = (
            len(self.xc) - 1, len(self.tc) - 1, nst, layers, nlat)

    def frame(self, k):
        th = self.ths[k]
        er = np.array([0.0, math.cos(th), math.sin(th)])
        return er, np.cross([1.0, 0.0, 0.0], er)

    def rho_bot(self, s):
        return np.sqrt(self.Ro ** 2 - s ** 2)

    def spos(self, k, s, x, eta):
        er, e3 = self.frame(k)
        rb = self.rho_bot(s)
        rho = rb + eta * (self.Rt - rb)
        return x[..., None] * np.array([1.0, 0, 0]) + s[..., None] * e3 + rho[..., None] * er

    def elements(self):
        """(block, conn [n, 20]) per block: panel, stringer 1, stringer 2."""
        yield "panel", self.pconn.reshape(-1, 20)
        for k, c in enumerate(self.sconn):
            yield f"s{k + 1}", c.reshape(-1, 20)

    def clamp_nodes(self):
        p = self.pid
        ids = [p[0], p[-1], p[:, 0], p[:, -1]] + [s[:, 0] for s in self.sid] + [s[:, -1] for s in self.sid]
        v = np.unique(np.concatenate([np.ravel(q) for q in ids]))
        return v[v > 0]

    def jacobian_check(self):
        """min and max det(dX/dxi) at the element centres (all elements)."""
        out = []
        _, dN = hex20(np.zeros((1, 3)))
        for _, conn in self.elements():
            X = self.coords[conn]                       # [n, 20, 3]
            J = np.einsum("nai,aj->nij", X, dN[0])
            out.append(np.linalg.det(J))
        d = np.concatenate(out)
        return d.min(), d.max()

    # ------------------------------------------------------------------ point location
    def locate(self, P):
        """Element connectivity [n, 20] and natural coordinates [n, 3] of points P [n, 3]."""
        n = len(P)
        conn = np.zeros((n, 20), np.int64)
        xi0 = np.zeros((n, 3))
        r = np.hypot(P[:, 1], P[:, 2])
        inpan = r <= self.Ro * (1 + 1e-12)
        if inpan.any():
            q = np.where(inpan)[0]
            th = np.arctan2(P[q, 2], P[q, 1])
            idx, nat = [], []
            for v, c in ((th, self.tc), (P[q, 0], self.xc), (r[q], self.rc)):
                e = np.clip(np.searchsorted(c, v, side="right") - 1, 0, len(c) - 2)
                idx.append(e)
                nat.append(np.clip(2 * (v - c[e]) / (c[e + 1] - c[e]) - 1, -1, 1))
            conn[q] = self.pconn[idx[0], idx[1], idx[2]]
            xi0[q] = np.stack(nat, -1)
        for k, th in enumerate(self.ths):
            er, e3 = self.frame(k)
            near = np.abs(np.arctan2(P[:, 2], P[:, 1]) - th) < 0.1
            q = np.where(~inpan & near)[0]
            if not len(q):
                continue
            s = P[q] @ e3
            rho = P[q] @ er
            rb = self.rho_bot(s)
            eta = (rho - rb) / (self.Rt - rb)
            idx, nat = [], []
            for v, c in ((s, self.sc), (P[q, 0], self.xc), (eta, self.ec)):
                e = np.clip(np.searchsorted(c, v, side="right") - 1, 0, len(c) - 2)
                idx.append(e)
                nat.append(np.clip(2 * (v - c[e]) / (c[e + 1] - c[e]) - 1, -1, 1))
            conn[q] = self.sconn[k][idx[0], idx[1], idx[2]]
            xi0[q] = np.stack(nat, -1)
        if (conn == 0).any():
            raise RuntimeError("points outside the solid")
        X = self.coords[conn]
        xi = xi0.copy()
        for _ in range(25):
            N, dN = hex20(xi)
            res = np.einsum("na,nai->ni", N, X) - P
            J = np.einsum("nai,naj->nij", X, dN)
            xi = xi - np.linalg.solve(J, res[..., None])[..., 0]
        N, _ = hex20(xi)
        res = np.abs(np.einsum("na,nai->ni", N, X) - P).max()
        # an output point on an exact arc can lie a hair outside its element's quadratic
        # interpolation of that arc (|xi| - 1 ~ 1e-6 on coarse meshes): evaluated there
        self.max_xi = max(getattr(self, "max_xi", 0.0), float(np.abs(xi).max()))
        if res > 1e-10 or np.abs(xi).max() > 1 + 1e-3:
            raise RuntimeError(f"Newton inversion: residual {res:.2e} m, max|xi| {np.abs(xi).max()}")
        return conn, xi


def inner_face_loads(mesh, q, ngauss=4):
    """{node: f} = int N_a (-q e_r) dA over the inner face r = Ri, exact cylinder:
    theta(xi) the quadratic through the face's three lattice angles, x linear."""
    g, w = np.polynomial.legendre.leggauss(ngauss)
    nat = [(-1, -1), (1, -1), (1, 1), (-1, 1), (0, -1), (1, 0), (0, 1), (-1, 0)]
    f = np.zeros((mesh.nnode + 1, 3))
    for a in range(len(mesh.tc) - 1):
        t3 = mesh.tl[2 * a:2 * a + 3]
        for b in range(len(mesh.xc) - 1):
            i, j = 2 * a, 2 * b
            # face nodes in nat order (xi along theta, eta along x), lattice k = 0
            ids = [mesh.pid[i, j, 0], mesh.pid[i + 2, j, 0], mesh.pid[i + 2, j + 2, 0],
                   mesh.pid[i, j + 2, 0], mesh.pid[i + 1, j, 0], mesh.pid[i + 2, j + 1, 0],
                   mesh.pid[i + 1, j + 2, 0], mesh.pid[i, j + 1, 0]]
            dx = 0.5 * (mesh.xc[b + 1] - mesh.xc[b])
            for xi, wx in zip(g, w):
                L3 = np.array([0.5 * xi * (xi - 1), 1 - xi * xi, 0.5 * xi * (xi + 1)])
                dL3 = np.array([xi - 0.5, -2 * xi, xi + 0.5])
                th, dth = L3 @ t3, dL3 @ t3
                tr = -q * np.array([0.0, math.cos(th), math.sin(th)]) * mesh.Ri * dth * dx
                for eta, we in zip(g, w):
                    for nid, (xa, ea) in zip(ids, nat):
                        f[nid] += sp.s8_shape(xi, eta, xa, ea) * wx * we * tr
    return f


def write_deck(path, mesh, loads, E, nu, elem):
    out = [f"** stiffened_panel_solid_ccx.py: two-stringer stiffened panel as a 3-D solid, {elem}",
           f"** panel {mesh.nho} x {mesh.nax} x {mesh.layers}, stringers {mesh.nlat} x {mesh.nax} x "
           f"{mesh.nst}, E={E} nu={nu}", "*NODE, NSET=NALL"]
    c = mesh.coords
    out += [f"{n}, {c[n, 0]:.15g}, {c[n, 1]:.15g}, {c[n, 2]:.15g}" for n in range(1, mesh.nnode + 1)]
    e = 0
    for name, conn in mesh.elements():
        out.append(f"*ELEMENT, TYPE={elem}, ELSET={name.upper()}")
        for row in conn:
            e += 1
            p = [str(v) for v in row]
            out.append(f"{e}, " + ", ".join(p[:15]) + ",")
            out.append(", ".join(p[15:]))
    out.append("*ELSET, ELSET=EALL")
    out.append(", ".join(name.upper() for name, _ in mesh.elements()))
    out.append("*NSET, NSET=CLAMP")
    out += [str(v) for v in mesh.clamp_nodes()]
    out += ["*MATERIAL, NAME=MAT", "*ELASTIC", f"{E:.15g}, {nu:.15g}",
            "*SOLID SECTION, ELSET=EALL, MATERIAL=MAT", "*STEP", "*STATIC", "*BOUNDARY",
            "CLAMP, 1, 3, 0.0", "*CLOAD"]
    fmax = np.abs(loads).max()
    clamp = set(mesh.clamp_nodes().tolist())
    for n in range(1, mesh.nnode + 1):
        if n in clamp:
            continue
        for d in range(3):
            if abs(loads[n, d]) > 1e-12 * fmax:
                out.append(f"{n}, {d + 1}, {loads[n, d]:.12g}")   # <= 12 digits (ccx 2.20)
    out += ["*NODE OUTPUT", "U", "*NODE PRINT, NSET=CLAMP, TOTALS=ONLY", "RF", "*END STEP"]
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
    return e


# --------------------------------------------------------------------------- output points
def read_points(path):
    """Per part: s, t (unique, sorted) and the rows' (x, y, z) as a [len(t), len(s), 3] grid."""
    d = np.loadtxt(path, delimiter=",", skiprows=1)
    parts = []
    for k in range(int(d[:, 0].max()) + 1):
        q = d[d[:, 0] == k]
        s, t = np.unique(q[:, 1]), np.unique(q[:, 2])
        if len(q) != len(s) * len(t):
            raise RuntimeError(f"part {k}: not a tensor grid")
        order = np.lexsort((q[:, 1], q[:, 2]))
        parts.append(dict(s=s, t=t, X=q[order, 3:6].reshape(len(t), len(s), 3)))
    return parts


def fake_shell_mesh(mesh):
    return types.SimpleNamespace(R=mesh.R, ths=mesh.ths)


def sample(mesh, disp, P):
    conn, xi = mesh.locate(P.reshape(-1, 3))
    N, _ = hex20(xi)
    return np.einsum("na,nai->ni", N, disp[conn]).reshape(P.shape)


def evaluate(mesh, disp, pts):
    fm = fake_shell_mesh(mesh)
    out = []
    h = mesh.h
    for part, G in enumerate(pts):
        s, t = G["s"], G["t"]
        if part == 0:
            th = np.radians(t)[:, None] + 0 * s[None]
            x = s[None] + 0 * th
            n = np.stack([0 * th, np.cos(th), np.sin(th)], -1)
            X = np.stack([x, mesh.R * np.cos(th), mesh.R * np.sin(th)], -1)
            Xt, Xb = X + 0.5 * h * n, X - 0.5 * h * n
        else:
            er, e3 = mesh.frame(part - 1)
            x = s[None] + 0 * t[:, None]
            X = x[..., None] * np.array([1.0, 0, 0]) + (mesh.R + t[:, None, None]) * er
            n = np.broadcast_to(e3, X.shape)
            Xt, Xb = X + 0.5 * h * e3, X - 0.5 * h * e3
        dev = np.abs(X - G["X"]).max()
        if dev > 1e-8:
            raise RuntimeError(f"part {part}: output point coordinates off by {dev:.2e}")
        U = sample(mesh, disp, X)
        Ut, Ub = sample(mesh, disp, Xt), sample(mesh, disp, Xb)
        D = Ut - Ub
        Rp = np.cross(n, D) / h
        rn, nn = sp.drilling(fm, part, s, t, U)
        out.append(dict(s=s, t=t, X=G["X"], U=U, r=Rp + rn[..., None] * nn, D=D, Umean=0.5 * (Ut + Ub)))
    return out


def write_csv(path, parts):
    rows = []
    for part, P in enumerate(parts):
        for jb, tv in enumerate(P["t"]):
            for ia, sv in enumerate(P["s"]):
                rows.append(((part, sv, tv) + tuple(P["X"][jb, ia]),
                             tuple(P["U"][jb, ia]) + tuple(P["r"][jb, ia])))
    common.write_table(path, ["part", "s", "t", "x", "y", "z"] + sp.NAMES, rows)


# --------------------------------------------------------------------------- driver
def solve(a, workdir, nax, nho, nst, layers, nlat, grade, elem):
    mesh = StiffenedSolidMesh(a, nax, nho, nst, layers, nlat, grade)
    jmin, jmax = mesh.jacobian_check()
    if jmin <= 0:
        raise RuntimeError(f"non-positive Jacobian at an element centre: {jmin}")
    q = -a.p * a.R / mesh.Ri            # traction magnitude along -e_r (p = -1e6: inward)
    loads = inner_face_loads(mesh, q)
    total = loads.sum(0)
    clamp = mesh.clamp_nodes()
    on_clamp = loads[clamp].sum(0)
    job = "stiff_solid"
    nel = write_deck(os.path.join(workdir, job + ".inp"), mesh, loads, a.E, a.nu, elem)
    dt = common.run_ccx(workdir, job, a.ccx)
    maxrss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0 ** 2
    coords, blocks = common.read_frd_blocks(os.path.join(workdir, job + ".frd"))
    disp = np.zeros((mesh.nnode + 1, 3))
    for nid, v in blocks["DISP"].items():
        disp[nid] = v
    cdev = max(np.abs(np.array(coords[n]) - mesh.coords[n]).max() for n in range(1, mesh.nnode + 1, 97))
    rf = common.read_rf_totals(os.path.join(workdir, job + ".dat"))
    deck = np.zeros(3)
    inc = False
    for line in open(os.path.join(workdir, job + ".inp")):
        if line.startswith("*"):
            inc = line.strip().upper() == "*CLOAD"
            continue
        if inc:
            nn, d, v = line.split(",")
            deck[int(d) - 1] += float(v)
    pts = read_points(a.points)
    parts = evaluate(mesh, disp, pts)
    return dict(mesh=mesh, parts=parts, time=dt, maxrss=maxrss, total=total, on_clamp=on_clamp,
                deck=deck, rf=rf, nel=nel, jac=(jmin, jmax), cdev=cdev, elem=elem)


def local_parts(res):
    fm = fake_shell_mesh(res["mesh"])
    return [sp.local(P, k, fm) for k, P in enumerate(res["parts"])]


def report(res, a):
    m = res["mesh"]
    print(f"FE mesh: panel {m.nho} (hoop) x {m.nax} (axial) x {m.layers} (layers) + 2 stringers "
          f"{m.nlat} (thickness) x {m.nax} x {m.nst} (height) = {res['nel']} {res['elem']}, "
          f"{m.nnode} nodes; ccx {res['time']:.1f} s, max RSS {res['maxrss']:.2f} GB")
    print(f"  Jacobian det at the element centres: min {res['jac'][0]:.3e}, max {res['jac'][1]:.3e}; "
          f".frd coordinates vs mesh: max dev {res['cdev']:.1e} m; output points: max|xi| "
          f"{m.max_xi:.8f}")
    th0, th1 = m.th0, m.th1
    exact = a.p * a.R * a.L * np.array([0.0, math.sin(th1) - math.sin(th0), math.cos(th0) - math.cos(th1)])
    print(f"  applied traction resultant (all inner-face nodes) sum f = {res['total']} N "
          f"(shell: p R L int n dtheta = {exact} N)")
    print(f"  of it on clamped nodes (not in the deck) {res['on_clamp']} N; *CLOAD of the deck read "
          f"back {res['deck']} N; ccx reaction totals at the clamp {res['rf']} N")
    P = res["parts"][0]
    jc = int(np.argmin(np.abs(P["t"] - 90.0)))
    ic = int(np.argmin(np.abs(P["s"] - a.L / 2)))
    print(f"  panel at (x, theta) = ({P['s'][ic]:.6g}, {P['t'][jc]:.6g} deg): u = {P['U'][jc, ic]}, "
          f"r = {P['r'][jc, ic]}")
    U = P["U"]
    print(f"  symmetry about theta = 90: max|uz(th) - uz(180 - th)| / max|uz| = "
          f"{np.abs(U[..., 2] - U[::-1, :, 2]).max() / np.abs(U[..., 2]).max():.2e}, "
          f"max|uy(th) + uy(180 - th)| / max|uy| = {np.abs(U[..., 1] + U[::-1, :, 1]).max() / np.abs(U[..., 1]).max():.2e}")
    Dn = (P["D"] * np.stack([0 * U[..., 0], np.cos(np.radians(P["t"]))[:, None] + 0 * U[..., 0],
                             np.sin(np.radians(P["t"]))[:, None] + 0 * U[..., 0]], -1)).sum(-1)
    print(f"  panel thickness change max|(u_top - u_bot).n| = {np.abs(Dn).max():.3e} m")
    sys.stdout.flush()


def group_diff(A, B, groups=(("panel", [0]), ("stringers", [1, 2]))):
    out = {}
    for lab, parts in groups:
        a = np.concatenate([A[p].reshape(-1, 6) for p in parts])
        b = np.concatenate([B[p].reshape(-1, 6) for p in parts])
        out[lab] = ([np.linalg.norm(a[:, k] - b[:, k]) / np.linalg.norm(b[:, k]) for k in range(6)],
                    [np.sum(a[:, k] * b[:, k]) / np.sum(b[:, k] ** 2) for k in range(6)])
    return out


def compare(res, path):
    """The shell reference against this solid: tools/accuracy.py's errors_stiffened (shell CSV as
    the points, the solid as the reference: its first table's convention), and rel L2 / ratios
    <S, R>/<R, R> with S = solid, R = shell at the common output points."""
    tmp = os.path.join("/tmp", f"stiff_solid_cmp_{os.getpid()}.csv")
    write_csv(tmp, res["parts"])
    sys.path.insert(0, os.path.join(HERE, ".."))
    import accuracy  # noqa: E402
    case = next(c for c in accuracy.CASES if c["kind"] == "stiffened")
    shell, solid = accuracy.read(path), accuracy.read(tmp)
    os.remove(tmp)
    print(f"\nshell reference {path} against the solid (accuracy.errors_stiffened(shell, solid), %):")
    print("| group | " + " | ".join(NAMES) + " |\n|---|" + "---|" * 6)
    for lab, r in accuracy.errors_stiffened(shell, solid, case).items():
        print(f"| {lab} | " + " | ".join(f"{r[k][0]:.2f}{'' if r[k][1] else '*'}" for k in NAMES) + " |")
    pts = read_points(path)
    d = np.loadtxt(path, delimiter=",", skiprows=1)
    shell_parts = []
    for k, G in enumerate(pts):
        q = d[d[:, 0] == k]
        order = np.lexsort((q[:, 1], q[:, 2]))
        V = q[order, 6:12].reshape(len(G["t"]), len(G["s"]), 6)
        shell_parts.append(dict(s=G["s"], t=G["t"], U=V[..., :3], r=V[..., 3:]))
    fm = fake_shell_mesh(res["mesh"])
    Sh = [sp.local(P, k, fm) for k, P in enumerate(shell_parts)]
    So = local_parts(res)
    print("\nsolid S against shell R at the output points: rel L2 ||S - R||/||R|| and <S, R>/<R, R>:")
    print("| group | measure | " + " | ".join(NAMES) + " |\n|---|---|" + "---|" * 6)
    for lab, (rl, ra) in group_diff(So, Sh).items():
        print(f"| {lab} | rel L2 | " + " | ".join(f"{v:.2e}" for v in rl) + " |")
        print(f"| {lab} | ratio | " + " | ".join(f"{v:.5f}" for v in ra) + " |")
    # diagnostic: the solid's face mean (u_top + u_bot)/2 instead of u at the mid-surface (the
    # shell tool's u is its fibre mean)
    alt = [dict(P, U=P["Umean"]) for P in res["parts"]]
    So2 = [sp.local(P, k, fm) for k, P in enumerate(alt)]
    print("\n(diagnostic) the same with the solid's u = (u(+) + u(-))/2 of the two faces:")
    for lab, (rl, ra) in group_diff(So2, Sh).items():
        print(f"| {lab} | rel L2 | " + " | ".join(f"{v:.2e}" for v in rl[:3]) + " |")
    for lab, (rl, ra) in group_diff(So2, So).items():
        print(f"| {lab} | face mean vs mid, rel L2 (of mid) | " + " | ".join(f"{v:.2e}" for v in rl[:3]) + " |")
    # the stringer rows above the panel (t >= h/2) only
    up = [P["t"] >= 0.5 * res["mesh"].h for P in res["parts"]]
    d = group_diff([So[k][up[k]] for k in (1, 2)], [Sh[k][up[k]] for k in (1, 2)],
                   groups=(("stringers, t >= h/2", [0, 1]),))
    for lab, (rl, ra) in d.items():
        print(f"| {lab} | rel L2 | " + " | ".join(f"{v:.2e}" for v in rl) + " |")
        print(f"| {lab} | ratio | " + " | ".join(f"{v:.5f}" for v in ra) + " |")
    P = res["parts"][0]
    jc = int(np.argmin(np.abs(P["t"] - 90.0)))
    ic = int(np.argmin(np.abs(P["s"] - 0.5 * res["mesh"].L)))
    print(f"panel centre ({P['s'][ic]:.6g}, {P['t'][jc]:.6g}): solid local {So[0][jc, ic]}, shell {Sh[0][jc, ic]}")


SPEC = re.compile(r"^(\d+)(?:x(\d+))?(?:s(\d+))?(?:l(\d+))?(?:w(\d+))?(?:g(\d+))?(e20)?$")


def parse(a, s):
    m = SPEC.match(s.strip())
    if not m:
        raise SystemExit(f"bad entry {s!r}: NAX[xNHO][sNST][lLAYERS][wNLAT][gGRADE][e20]")
    nax = int(m.group(1))
    return dict(nax=nax, nho=int(m.group(2) or nax), nst=int(m.group(3) or a.nst),
                layers=int(m.group(4) or a.layers), nlat=int(m.group(5) or a.nlat),
                grade=int(m.group(6)) if m.group(6) is not None else a.grade,
                elem="C3D20" if m.group(7) else a.elem)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--R", type=float, default=sp.R_DEFAULT)
    p.add_argument("--L", type=float, default=sp.L_DEFAULT)
    p.add_argument("--theta", type=float, nargs=2, default=sp.THETA_DEFAULT)
    p.add_argument("--stringers", type=float, nargs="+", default=sp.STRINGERS_DEFAULT)
    p.add_argument("--Hs", type=float, default=sp.HS_DEFAULT, help="stringer top above the panel mid-surface")
    p.add_argument("--h", type=float, default=sp.H_DEFAULT)
    p.add_argument("--p", type=float, default=sp.P_DEFAULT, help="shell pressure on the mid-surface area (-1e6: inward)")
    p.add_argument("--E", type=float, default=sp.E_DEFAULT)
    p.add_argument("--nu", type=float, default=sp.NU_DEFAULT)
    p.add_argument("--nax", type=int, default=60)
    p.add_argument("--nho", type=int, default=None, help="panel hoop elements outside the footprints, about (= nax)")
    p.add_argument("--nst", type=int, default=3, help="stringer elements over the free height (3)")
    p.add_argument("--layers", type=int, default=4, help="panel layers (even, 4)")
    p.add_argument("--nlat", type=int, default=4, help="stringer elements through its thickness (4)")
    p.add_argument("--grade", type=int, default=0, help="geometric refinement levels at the clamped edges (0)")
    p.add_argument("--elem", default="C3D20R", choices=["C3D20R", "C3D20"])
    p.add_argument("--points", default=POINTS_DEFAULT, help="CSV whose points are the output points")
    p.add_argument("--out", help="CSV to write (with --convergence: the last entry's)")
    p.add_argument("--compare", help="shell reference CSV to compare with (each entry)")
    p.add_argument("--convergence", help="entries NAX[xNHO][sNST][lLAYERS][wNLAT][gGRADE][e20]")
    common.add_work_args(p)
    a = p.parse_args(argv)
    entries = a.convergence.split(",") if a.convergence else [
        f"{a.nax}x{a.nho or a.nax}s{a.nst}l{a.layers}w{a.nlat}g{a.grade}" + ("e20" if a.elem == "C3D20" else "")]
    results = []
    with common.work_dir(a, "stiff_solid_ccx_") as base:
        for s in entries:
            o = parse(a, s)
            wd = os.path.join(base, s)
            os.makedirs(wd, exist_ok=True)
            print(f"--- {s}")
            res = solve(a, wd, **o)
            report(res, a)
            if a.compare:
                compare(res, a.compare)
            results.append((s, res))
            if a.out and len(results) == len(entries):
                write_csv(a.out, res["parts"])
                print(f"wrote {a.out} (entry {s})")
            if not a.keep and not a.workdir:
                for f in os.listdir(wd):
                    os.remove(os.path.join(wd, f))
            sys.stdout.flush()
    if len(results) > 1:
        ref = local_parts(results[-1][1])
        print(f"\nrel L2 differences of the local components at the output points against {results[-1][0]} "
              "(panel: axial, hoop, normal; stringers: x, radial, x x radial; both together):")
        print("| entry | FE mesh | nodes | ccx s | group | " + " | ".join(NAMES) + " |\n|---|---|---|---|---|" + "---|" * 6)
        for s, res in results[:-1]:
            m = res["mesh"]
            for lab, (rl, _) in group_diff(local_parts(res), ref).items():
                print(f"| {s} | {m.nho}x{m.nax}x{m.layers} + 2x{m.nlat}x{m.nax}x{m.nst} | {m.nnode} | "
                      f"{res['time']:.0f} | {lab} | " + " | ".join(f"{v:.1e}" for v in rl) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
