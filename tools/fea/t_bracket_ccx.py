#!/usr/bin/python3
r"""Independent CalculiX (ccx) reference for the T bracket, examples/03b_t_joint.

Geometry (SI units), both plates h = 0.01 m, E = 200e9 Pa, nu = 0.3, linear static:
  * flange: plate in the x-y plane, x in [0, L], y in [0, B], z = 0 (L = 1, B = 0.42);
  * web:    plate in the x-z plane at y = B/2 = 0.21, x in [0, L], z in [0, H] (H = 0.2);
    its bottom edge z = 0 is the flange's centre line: the two plates SHARE their nodes
    along the junction line y = 0.21, z = 0;
  * both plates clamped along x = 0 (*BOUNDARY DOFs 1-6 on the shell nodes of both
    clamped edges);
  * a force Fz = -1000 N at the web node (0.99, 0.21, 0.18), the material point that
    pdshell loads.  By default it is spread uniformly over the web square of side
    `--patch` = 0.02 m around that node (the case's PD cell), as consistent nodal
    forces; `--patch 0` puts it on the node alone, `--load-at` moves the centre.  Why
    the patch: ccx solves a one-brick-thick 3D solid, and a force on one node of it has
    a local displacement that grows without bound under mesh refinement (README, "T
    bracket"), which no shell model (nor pdshell) has.

Mesh: structured S8R shells (8-node, quadratic, reduced integration) on both plates,
as in flat_shell_ccx.py (whose graded axis and ccx driver are reused by importing it;
curved_panel_ccx.py provides the general .frd reader and the plane-stress material of
the `--elem S8 --material ps` cross-check).  The FE corner lines are a regular output
grid
    x = a L/nx,  y = b (B/2)/ny_half  (flange),  z = c H/nz  (web)
split `--refine` times, plus the flat tool's geometric grading of the first x interval
towards the clamp (`--grade` levels, ratio 1/2).  y = B/2 is a corner line of the
flange, so the web's bottom edge nodes (corner and mid-side) are flange nodes.  The
defaults (nx = 100, ny_half = 21, nz = 20) put output nodes at multiples of 0.01 m, so
that (0.99, 0.21, 0.18) and (1, 0.21, 0.2) are both nodes.

ccx expands every S8R into one layer of C3D20R bricks.  At the junction the shell
normals of the two plates differ (+z and +y): each plate gets its own expanded fibre
there and ccx ties them together (a "knot"; the log does not say so).  Observed
(README): the two fibres share the mid-surface displacement to 2e-12 m, the rotation
they both see (theta_x, tested with a lateral load) to 5e-8 relative, and the fibre
stretch: a rigid body plus a uniform expansion.  That is the usual shell idealisation
of a welded T joint, and it matches pdshell's joint points (one set of 6 DOFs shared
by both parts).  Results are requested on the expanded nodes (*NODE OUTPUT,
OUTPUT=3D, binary .frd, float32); the mid-surface displacement of every shell node is
taken from the expanded bricks' connectivity in the .frd (see `extract`), averaged
over the elements that contain the node:
  * corner nodes: the brick's through-thickness mid-edge node (the middle node);
  * mid-side nodes (C3D20R has no middle node there): the mean of the two fibre end
    nodes.

Output CSV (--out): header x,y,z,ux,uy,uz, the regular-grid corner nodes of the flange
(sorted by y then x) then of the web above the junction (z > 0, sorted by z then x).

Committed reference (about 1.5 min on 2 cores, 5.6 GB peak memory):
    /usr/bin/python3 tools/fea/t_bracket_ccx.py --refine 2 --out tests/reference/t_bracket_ccx.csv
Mesh study and load sensitivity (no CSV):
    /usr/bin/python3 tools/fea/t_bracket_ccx.py --convergence 50x10x10,100x21x20,100x21x20r2
    ... --patch 0 (point load), --patch 0.01, --elem S8 --material ps, --grade 0,
    --patch 0 --load-at 1 0.21 0.2
"""

import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import flat_shell_ccx as fs  # noqa: E402
import curved_panel_ccx as cp  # noqa: E402

E_DEFAULT = 200e9
NU_DEFAULT = 0.3
H_DEFAULT = 0.01
L_DEFAULT = 1.0
B_DEFAULT = 0.42      # flange width
HW_DEFAULT = 0.2      # web height
F_DEFAULT = -1000.0   # Fz [N]
LOAD_AT_DEFAULT = (0.99, 0.21, 0.18)
PATCH_DEFAULT = 0.02  # the case's PD cell: spacing 0.02 m (see the module docstring)
PROBES = ((0.99, 0.21, 0.18), (1.0, 0.21, 0.2), (1.0, 0.21, 0.0), (1.0, 0.0, 0.0))


# --------------------------------------------------------------------------- mesh
def lattice(c):
    """Corner coordinates -> lattice (corners and mid-points)."""
    c = np.asarray(c, float)
    l = np.empty(2 * len(c) - 1)
    l[0::2] = c
    l[1::2] = 0.5 * (c[1:] + c[:-1])
    return l


class TMesh:
    """Flange lattice (i, j): x = xl[i], y = yl[j], z = 0; web lattice (i, k):
    x = xl[i], y = B/2, z = zl[k].  Web row k = 0 is flange row j = jm (y = B/2).

    Node numbers: flange j*ni + i + 1; web (k >= 1) ni*nj + (k-1)*ni + i + 1.
    Lattice points with both indices odd are element centres (no node, serendipity).
    """

    def __init__(self, xc, yc, zc, B):
        self.xc, self.yc, self.zc = (np.asarray(v, float) for v in (xc, yc, zc))
        self.B = B
        self.xl, self.yl, self.zl = lattice(self.xc), lattice(self.yc), lattice(self.zc)
        self.ni, self.nj, self.nk = len(self.xl), len(self.yl), len(self.zl)
        jm = int(np.argmin(np.abs(self.yl - B / 2)))
        if abs(self.yl[jm] - B / 2) > 1e-12 or jm % 2:
            raise ValueError("y = B/2 must be a corner line of the flange mesh")
        self.jm = jm
        self.n_elem = (len(self.xc) - 1) * (len(self.yc) - 1 + len(self.zc) - 1)
        self.junction_ids = {self.fid(i, jm) for i in range(0, self.ni, 2)}

    # --- node ids and positions
    def fid(self, i, j):
        return j * self.ni + i + 1

    def wid(self, i, k):
        if k == 0:
            return self.fid(i, self.jm)
        return self.ni * self.nj + (k - 1) * self.ni + i + 1

    def fpos(self, i, j):
        return self.xl[i], self.yl[j], 0.0

    def wpos(self, i, k):
        return self.xl[i], self.B / 2, self.zl[k]

    def nodes(self):
        """(id, (x, y, z), plate, i, j-or-k) for every node; junction nodes once (flange)."""
        for j in range(self.nj):
            for i in range(self.ni):
                if i % 2 and j % 2:
                    continue
                yield self.fid(i, j), self.fpos(i, j), "flange", i, j
        for k in range(1, self.nk):
            for i in range(self.ni):
                if i % 2 and k % 2:
                    continue
                yield self.wid(i, k), self.wpos(i, k), "web", i, k

    def elements(self):
        e = 0
        # flange: corners counter-clockwise seen from +z -> normal +z
        # (mid-side nodes 5 (1-2), 6 (2-3), 7 (3-4), 8 (4-1))
        for b in range(len(self.yc) - 1):
            for a in range(len(self.xc) - 1):
                e += 1
                i, j, n = 2 * a, 2 * b, self.fid
                yield e, "flange", (n(i, j), n(i + 2, j), n(i + 2, j + 2), n(i, j + 2),
                                    n(i + 1, j), n(i + 2, j + 1), n(i + 1, j + 2), n(i, j + 1))
        # web: (x, z) -> (x, z+dz) -> (x+dx, z+dz) -> (x+dx, z): z^ x x^ = +y normal
        for c in range(len(self.zc) - 1):
            for a in range(len(self.xc) - 1):
                e += 1
                i, k, n = 2 * a, 2 * c, self.wid
                yield e, "web", (n(i, k), n(i, k + 2), n(i + 2, k + 2), n(i + 2, k),
                                 n(i, k + 1), n(i + 1, k + 2), n(i + 2, k + 1), n(i + 1, k))

    def clamp_nodes(self):
        ids = [self.fid(0, j) for j in range(self.nj)]
        ids += [self.wid(0, k) for k in range(1, self.nk)]
        return ids

    def nearest_node(self, p):
        """Node nearest to p = (x, y, z) and its distance."""
        best = None
        for nid, X, *_ in self.nodes():
            d = math.dist(X, p)
            if best is None or d < best[1]:
                best = (nid, d, X)
        return best


# --------------------------------------------------------------------------- deck
def patch_loads(mesh, centre, size, F):
    """Consistent nodal forces {node: Fz} of the force F spread uniformly over the web
    square of side `size` centred at centre = (x, z), clipped to the web (the total
    stays F).  Each web element's overlap with the square is integrated with 3 x 3
    Gauss points on the overlap (exact for the S8 shape functions), so the square
    need not align with the mesh.  Uniform loads on S8 give negative corner forces;
    that is the consistent load."""
    xc, zc = mesh.xc, mesh.zc
    x0, x1 = max(centre[0] - size / 2, xc[0]), min(centre[0] + size / 2, xc[-1])
    z0, z1 = max(centre[1] - size / 2, zc[0]), min(centre[1] + size / 2, zc[-1])
    q = F / ((x1 - x0) * (z1 - z0))
    g, w = np.polynomial.legendre.leggauss(3)
    out = {}
    for c in range(len(zc) - 1):
        for a in range(len(xc) - 1):
            ax, bx = max(x0, xc[a]), min(x1, xc[a + 1])
            az, bz = max(z0, zc[c]), min(z1, zc[c + 1])
            if bx - ax <= 1e-9 * size or bz - az <= 1e-9 * size:
                continue   # no overlap (or a round-off sliver of one)
            i, k = 2 * a, 2 * c
            for gx, wx in zip(g, w):
                for gz, wz in zip(g, w):
                    x = 0.5 * (ax + bx) + 0.5 * (bx - ax) * gx
                    z = 0.5 * (az + bz) + 0.5 * (bz - az) * gz
                    dA = 0.25 * (bx - ax) * (bz - az) * wx * wz
                    xi = 2 * (x - xc[a]) / (xc[a + 1] - xc[a]) - 1
                    eta = 2 * (z - zc[c]) / (zc[c + 1] - zc[c]) - 1
                    for (ii, kk), Na in s8_shape(i, k, xi, eta):
                        n = mesh.wid(ii, kk)
                        out[n] = out.get(n, 0.0) + q * Na * dA
    # (nodes whose shape functions vanish on the square get exact zeros up to round-off)
    return {n: f for n, f in out.items() if abs(f) > 1e-12 * abs(F)}


def s8_shape(i, j, xi, eta):
    """[((lattice i, j), N)] of the 8 nodes of the element with lower-left corner
    lattice point (i, j), at local (xi, eta) in [-1, 1]^2."""
    res = []
    for (di, dj), xa, ea in (((0, 0), -1, -1), ((2, 0), 1, -1), ((2, 2), 1, 1), ((0, 2), -1, 1)):
        res.append(((i + di, j + dj),
                    0.25 * (1 + xa * xi) * (1 + ea * eta) * (xa * xi + ea * eta - 1)))
    for (di, dj), ea in (((1, 0), -1), ((1, 2), 1)):
        res.append(((i + di, j + dj), 0.5 * (1 - xi * xi) * (1 + ea * eta)))
    for (di, dj), xa in (((2, 1), 1), ((0, 1), -1)):
        res.append(((i + di, j + dj), 0.5 * (1 + xa * xi) * (1 - eta * eta)))
    return res


def write_deck(path, mesh, h, loads, E, nu, elem="S8R", material="iso"):
    """loads: {shell node: Fz [N]}."""
    out = []
    out.append(f"** t_bracket_ccx.py: T bracket (flange x-y, web x-z at y = B/2), {elem}, "
               f"material {material}")
    out.append(f"** L={mesh.xc[-1]} B={mesh.B} H={mesh.zc[-1]} h={h} E={E} nu={nu} "
               f"Fz={sum(loads.values()):.9g} on {len(loads)} node(s); FE "
               f"{len(mesh.xc) - 1}x({len(mesh.yc) - 1}+"
               f"{len(mesh.zc) - 1})")
    out.append("*NODE, NSET=NALL")
    for n, (x, y, z), *_ in sorted(mesh.nodes()):
        out.append(f"{n}, {x:.15g}, {y:.15g}, {z:.15g}")
    for plate in ("flange", "web"):
        out.append(f"*ELEMENT, TYPE={elem}, ELSET={plate.upper()}")
        for e, p, c in mesh.elements():
            if p == plate:
                out.append(f"{e}, " + ", ".join(str(k) for k in c))
    out.append("*ELSET, ELSET=EALL")
    out.append("FLANGE, WEB")
    out.append("*NSET, NSET=CLAMP")
    out.extend(str(n) for n in mesh.clamp_nodes())
    out.append("*MATERIAL, NAME=MAT")
    # iso: isotropic (as the flat tool); ps: the curved tool's plane-stress material
    # (nu13 = nu23 = 0 about the shell normal), an independent cross-check
    out.extend(cp.material_lines(E, nu, material))
    out.append("*SHELL SECTION, ELSET=EALL, MATERIAL=MAT")
    out.append(f"{h:.15g}")
    out.append("*STEP")
    out.append("*STATIC")
    # Clamp on both plates: see flat_shell_ccx.write_deck (DOFs 1-3 alone are a hinge;
    # rotations must be held).  Web fibre along y: DOF 4 (about x) holds its relative
    # z motion, DOF 6 (about z) its relative x motion, DOF 5 (about the fibre) is
    # degenerate; flange fibre along z: DOFs 4, 5 active, 6 degenerate.  So 1-6.
    out.append("*BOUNDARY")
    out.append("CLAMP, 1, 6, 0.0")
    out.append("*CLOAD")
    for n in sorted(loads):
        # at most 12 digits: ccx silently misreads longer fields (seen: a 21-character
        # "-1.28395324815412e-14" became about -1e-2 N)
        out.append(f"{n}, 3, {loads[n]:.12g}")
    out.append("*NODE OUTPUT, OUTPUT=3D")
    out.append("U, RF")
    out.append("*NODE PRINT, NSET=CLAMP, TOTALS=ONLY")
    out.append("RF")
    out.append("*END STEP")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


# --------------------------------------------------------------------------- post
read_frd_elements = common.read_frd_elements


def extract(mesh, h, coords, disp, forc, elements):
    """Mid-surface displacement of every shell node from the expanded 3D nodes.

    Uses the expanded bricks' connectivity as the .frd lists it (CalculiX GraphiX
    he20 order, which differs from the input C3D20 order: bottom corners 1-4, top
    corners 5-8, bottom mid-edges 9-12, THROUGH-THICKNESS mid-edges 13-16, top
    mid-edges 17-20; checked geometrically below): shell corner c (0..3) -> middle
    node 13+c, shell mid-side node m (0..3) -> mean of 9+m and 17+m.  Every shell
    node is evaluated in every element that contains it and averaged; 'spread' is the
    largest deviation between the elements (non-zero only at the junction, where each
    plate has its own expanded nodes).
    Returns {node id: u (3,)} and diagnostics."""
    vals = {}
    for e, plate, c in mesh.elements():
        typ, en = elements[e]
        if typ != 4:
            raise RuntimeError(f"element {e}: expanded type {typ}, expected 20-node brick")
        for s in range(4):
            vals.setdefault(c[s], []).append(np.array(disp[en[12 + s]], float))
        for s in range(4):
            vals.setdefault(c[4 + s], []).append(
                0.5 * (np.array(disp[en[8 + s]], float) + np.array(disp[en[16 + s]], float)))
    # junction corner nodes: each plate has its own expanded fibre there.  Per plate,
    # the fibre rotation theta = f x (u_top - u_bot)/|f|^2 (f = X_top - X_bot; only the
    # part normal to f is seen) and the fibre stretch (u_top - u_bot).f/|f|^2.  A knot
    # (rigid body + uniform expansion, see README) gives both plates the same theta_x
    # (the one component both fibres see; ~0 here by symmetry) and the same stretch.
    jun = {}
    for e, plate, c in mesh.elements():
        en = elements[e][1]
        for s in range(4):
            if c[s] in mesh.junction_ids:
                f = np.array(coords[en[4 + s]]) - np.array(coords[en[s]])
                d = np.array(disp[en[4 + s]], float) - np.array(disp[en[s]], float)
                jun[(c[s], plate)] = (np.cross(f, d)[0] / f.dot(f), d.dot(f) / f.dot(f))
    jf = np.array([jun[(n, "flange")] for n in sorted(mesh.junction_ids)])
    jw = np.array([jun[(n, "web")] for n in sorted(mesh.junction_ids)])
    U, spread = {}, 0.0
    for nid, v in vals.items():
        v = np.array(v)
        U[nid] = v.mean(axis=0)
        spread = max(spread, float(np.abs(v - U[nid]).max()))
    # geometric check of the connectivity reading: the middle node sits on the shell node
    dev = 0.0
    pos = {nid: np.array(X) for nid, X, *_ in mesh.nodes()}
    for e, plate, c in list(mesh.elements())[:: max(1, mesh.n_elem // 200)]:
        en = elements[e][1]
        for s in range(4):
            dev = max(dev, float(np.abs(np.array(coords[en[12 + s]]) - pos[c[s]]).max()))
            mids = 0.5 * (np.array(coords[en[8 + s]]) + np.array(coords[en[16 + s]]))
            dev = max(dev, float(np.abs(mids - pos[c[4 + s]]).max()))
            fib = np.array(coords[en[4 + s]]) - np.array(coords[en[s]])
            dev = max(dev, abs(np.linalg.norm(fib) - h))
    if dev > 1e-9:
        raise RuntimeError(f"expanded brick geometry not as expected (deviation {dev:.3e})")
    # equilibrium: ccx nodal forces (= internal forces) summed over the expanded nodes
    # on the clamp plane x = 0 (the support reaction) and over all others (= the load)
    f_clamp, f_rest = np.zeros(3), np.zeros(3)
    for nid, X in coords.items():
        if nid in forc:
            if abs(X[0]) < 1e-12:
                f_clamp += forc[nid]
            else:
                f_rest += forc[nid]
    diag = {"max |u(one element) - u(mean of its elements)| over nodes (junction) [m]": spread,
            "junction: max|theta_x| of the flange / web fibres [rad]":
                (float(np.abs(jf[:, 0]).max()), float(np.abs(jw[:, 0]).max())),
            "junction: max|theta_x(flange) - theta_x(web)| [rad]":
                float(np.abs(jf[:, 0] - jw[:, 0]).max()),
            "junction: max fibre stretch, max|stretch(flange) - stretch(web)|":
                (float(np.abs(jf[:, 1]).max()), float(np.abs(jf[:, 1] - jw[:, 1]).max())),
            "RF over expanded nodes at x = 0 (reaction) [N]": f_clamp,
            "RF over all other expanded nodes (= applied load) [N]": f_rest}
    return U, diag


def interp(mesh, U, p):
    """u at a point of the mid-surface by the S8 shape functions of the containing
    element (exact at nodes)."""
    x, y, z = p
    if abs(z) < 1e-12:
        s, sc, nid = y, mesh.yc, mesh.fid
    elif abs(y - mesh.B / 2) < 1e-12:
        s, sc, nid = z, mesh.zc, mesh.wid
    else:
        raise ValueError(f"{p} is on neither plate")
    a = min(max(int(np.searchsorted(mesh.xc, x) - 1), 0), len(mesh.xc) - 2)
    b = min(max(int(np.searchsorted(sc, s) - 1), 0), len(sc) - 2)
    xi = 2 * (x - mesh.xc[a]) / (mesh.xc[a + 1] - mesh.xc[a]) - 1
    eta = 2 * (s - sc[b]) / (sc[b + 1] - sc[b]) - 1
    u = np.zeros(3)
    for (ii, jj), Na in s8_shape(2 * a, 2 * b, xi, eta):
        u += Na * U[nid(ii, jj)]
    return u


# --------------------------------------------------------------------------- driver
def build_mesh(nx, ny_half, nz, refine, grade, ratio, L=L_DEFAULT, B=B_DEFAULT,
               H=HW_DEFAULT):
    xc = fs.graded_axis(nx * refine, L, grade, 0, ratio)
    yh = fs.graded_axis(ny_half * refine, B / 2, 0, 0, ratio)
    yc = np.concatenate([yh, B / 2 + yh[1:]])
    yc[-1] = B
    zc = fs.graded_axis(nz * refine, H, 0, 0, ratio)
    return TMesh(xc, yc, zc, B)


def solve(nx, ny_half, nz, workdir, refine=1, grade=fs.GRADE_DEFAULT, ratio=0.5,
          h=H_DEFAULT, F=F_DEFAULT, load_at=LOAD_AT_DEFAULT, E=E_DEFAULT, nu=NU_DEFAULT,
          ccx="ccx", elem="S8R", material="iso", job="t_bracket", patch=PATCH_DEFAULT,
          web_height=HW_DEFAULT):
    """patch > 0: F spread over the web square of that side centred at the node nearest
    load_at; patch = 0: F on that node alone (point load)."""
    mesh = build_mesh(nx, ny_half, nz, refine, grade, ratio, H=web_height)
    load_node, dist, Xl = mesh.nearest_node(load_at)
    if patch > 0:
        if abs(Xl[1] - mesh.B / 2) > 1e-12:
            raise ValueError("a patch load must be centred on the web")
        loads = patch_loads(mesh, (Xl[0], Xl[2]), patch, F)
    else:
        loads = {load_node: F}
    write_deck(os.path.join(workdir, job + ".inp"), mesh, h, loads, E, nu, elem, material)
    dt = fs.run_ccx(workdir, job, ccx)
    coords, blocks = cp.read_frd_results(os.path.join(workdir, job + ".frd"))
    elements = read_frd_elements(os.path.join(workdir, job + ".frd"))
    U, diag = extract(mesh, h, coords, blocks["DISP"], blocks.get("FORC", {}), elements)
    rf = fs.read_rf_totals(os.path.join(workdir, job + ".dat"))
    probes = {p: interp(mesh, U, p) for p in PROBES}
    return dict(mesh=mesh, U=U, diag=diag, rf=rf, time=dt, load_node=load_node, patch=patch,
                n_loaded=len(loads), load_sum=sum(loads.values()),
                load_X=Xl, load_dist=dist, probes=probes, nx=nx, ny_half=ny_half, nz=nz,
                refine=refine, grade=grade, elem=elem, material=material, h=h, F=F, E=E,
                nu=nu)


def output_rows(res):
    """Regular-grid corner nodes: flange (by y, then x), then web z > 0 (by z, then x)."""
    m, U = res["mesh"], res["U"]
    nx, nyh, nz = res["nx"], res["ny_half"], res["nz"]
    L, B, H = m.xc[-1], m.B, m.zc[-1]

    def idx(lat, v):
        k = int(np.argmin(np.abs(lat - v)))
        assert abs(lat[k] - v) < 1e-12 and k % 2 == 0
        return k

    xs = [a * L / nx for a in range(nx + 1)]
    ys = [b * (B / 2) / nyh for b in range(2 * nyh + 1)]
    zs = [c * H / nz for c in range(1, nz + 1)]
    rows = []
    for y in ys:
        j = idx(m.yl, y)
        for x in xs:
            rows.append((x, y, 0.0, U[m.fid(idx(m.xl, x), j)]))
    for z in zs:
        k = idx(m.zl, z)
        for x in xs:
            rows.append((x, B / 2, z, U[m.wid(idx(m.xl, x), k)]))
    return rows


def write_csv(path, res):
    common.write_table(path, ["x", "y", "z", "ux", "uy", "uz"],
                       (((x, y, z), u) for x, y, z, u in output_rows(res)))


def beam_theory(F, E, nu, L=L_DEFAULT, B=B_DEFAULT, H=HW_DEFAULT, h=H_DEFAULT, x=None):
    """Cantilever of the thin-walled T section (flange midline z = 0, web z in [0, H]),
    tip load F at x = a (default L); deflection at x = a."""
    a = L if x is None else x
    Af, Aw = B * h, H * h
    zc = Aw * H / 2 / (Af + Aw)
    I = B * h ** 3 / 12 + Af * zc ** 2 + h * H ** 3 / 12 + Aw * (H / 2 - zc) ** 2
    G = E / (2 * (1 + nu))
    eb = F * a ** 3 / (3 * E * I)
    shear = F * a / (G * Aw)          # web carries the shear, ks = 1
    return dict(zc=zc, I=I, eb=eb, shear=shear)


def report(res):
    m = res["mesh"]
    print(f"output grid nx={res['nx']} ny_half={res['ny_half']} nz={res['nz']}, refine "
          f"{res['refine']}, grade {res['grade']}: FE mesh {len(m.xc) - 1} x ({len(m.yc) - 1} "
          f"flange + {len(m.zc) - 1} web) = {m.n_elem} {res['elem']} ({res['material']}), "
          f"ccx time {res['time']:.1f} s")
    how = (f"spread uniformly over the {res['patch']} m web square centred at"
           if res["patch"] > 0 else "on the single node")
    print(f"load Fz = {res['F']} N {how} node {res['load_node']} {tuple(res['load_X'])} "
          f"(distance to the requested point {res['load_dist']:.2e} m; {res['n_loaded']} "
          f"loaded node(s), sum {res['load_sum']:.9g} N)")
    for p, u in res["probes"].items():
        print(f"  u at {p}: ux = {u[0]:.7e}  uy = {u[1]:.7e}  uz = {u[2]:.7e}")
    if res["rf"] is not None:
        print(f"  ccx *NODE PRINT TOTALS RF at the clamp: {res['rf']}")
    for k, v in res["diag"].items():
        print(f"  {k}: {v}")
    lx = res["load_X"][0]
    bt = beam_theory(res["F"], res["E"], res["nu"], H=res["mesh"].zc[-1], x=lx)
    print(f"  beam theory (T section, z_c = {bt['zc']:.6f} m, I = {bt['I']:.6e} m^4), load "
          f"and deflection at x = {lx}: Euler-Bernoulli {bt['eb']:.5e} m, + web shear "
          f"{bt['shear']:.5e} = {bt['eb'] + bt['shear']:.5e} m")


def parse_mesh_list(s):
    """'50x10x10,100x21x20r2' -> [(nx, ny_half, nz, refine)]."""
    out = []
    for e in s.split(","):
        e = e.strip().lower()
        r = 1
        if "r" in e:
            e, rr = e.split("r")
            r = int(rr)
        nx, nyh, nz = (int(v) for v in e.split("x"))
        out.append((nx, nyh, nz, r))
    return out


def convergence(a, base):
    rows = []
    for nx, nyh, nz, r in parse_mesh_list(a.convergence):
        wd = os.path.join(base, f"m{nx}x{nyh}x{nz}r{r}")
        os.makedirs(wd, exist_ok=True)
        res = solve(nx, nyh, nz, wd, r, a.grade, a.ratio, a.h, a.F, tuple(a.load_at), a.E,
                    a.nu, a.ccx, a.elem, a.material, patch=a.patch,
                    web_height=a.web_height)
        report(res)
        m = res["mesh"]
        rows.append((f"{nx}x{nyh}x{nz} r{r}", f"{len(m.xc) - 1}x({len(m.yc) - 1}+"
                     f"{len(m.zc) - 1})", res["probes"], res["time"],
                     res["diag"]["RF over expanded nodes at x = 0 (reaction) [N]"][2]))
        print(flush=True)
    ref = rows[-1][2]
    p0, p1 = PROBES[0], PROBES[1]
    print(f"load at {tuple(a.load_at)}, patch {a.patch}; {a.elem} {a.material}, grade "
          f"{a.grade}; relative to the last mesh:")
    print(f"| grid | FE mesh | uz{p0} | d | uz{p1} | d | reaction Fz | ccx s |")
    print("|---|---|---|---|---|---|---|---|")
    for g, fe, pr, t, rz in rows:
        print(f"| {g} | {fe} | {pr[p0][2]:.7e} | {(pr[p0][2] / ref[p0][2] - 1) * 100:+.3f}% | "
              f"{pr[p1][2]:.7e} | {(pr[p1][2] / ref[p1][2] - 1) * 100:+.3f}% | {rz:.4f} | "
              f"{t:.0f} |")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--nx", type=int, default=100, help="output intervals along x (100)")
    p.add_argument("--ny-half", type=int, default=21,
                   help="output intervals across each flange half, y in [0, B/2] (21)")
    p.add_argument("--nz", type=int, default=20, help="output intervals up the web (20)")
    p.add_argument("--refine", type=int, default=1,
                   help="FE elements per output interval (1)")
    p.add_argument("--grade", type=int, default=fs.GRADE_DEFAULT,
                   help="geometric refinement levels towards the clamp x = 0 (%d); 0 = "
                   "uniform" % fs.GRADE_DEFAULT)
    p.add_argument("--ratio", type=float, default=0.5, help="grading ratio (0.5)")
    p.add_argument("--h", type=float, default=H_DEFAULT, help="thickness [m] (0.01)")
    p.add_argument("--web-height", type=float, default=HW_DEFAULT,
                   help="web height H [m] (0.2); keep H/nz a divisor of the load's z")
    p.add_argument("--F", type=float, default=F_DEFAULT, help="force Fz [N] (-1000)")
    p.add_argument("--load-at", type=float, nargs=3, default=list(LOAD_AT_DEFAULT),
                   metavar=("X", "Y", "Z"),
                   help="the load goes to the node nearest this point (0.99 0.21 0.18)")
    p.add_argument("--patch", type=float, default=PATCH_DEFAULT,
                   help="side [m] of the web square over which the load is spread, centred "
                   "at that node (%g = the case's PD point spacing); 0 = point load on "
                   "the node" % PATCH_DEFAULT)
    p.add_argument("--elem", default="S8R", choices=["S8R", "S8"],
                   help="shell element (S8R)")
    p.add_argument("--material", default="iso", choices=["iso", "ps"],
                   help="iso: isotropic (default); ps: plane-stress material of "
                   "curved_panel_ccx.py (cross-check)")
    p.add_argument("--E", type=float, default=E_DEFAULT, help="Young's modulus (200e9)")
    p.add_argument("--nu", type=float, default=NU_DEFAULT, help="Poisson ratio (0.3)")
    p.add_argument("--out", help="CSV to write (x,y,z,ux,uy,uz)")
    common.add_work_args(p)
    p.add_argument("--convergence",
                   help="comma-separated meshes NXxNYHALFxNZ[rK]: mesh study, no CSV")
    a = p.parse_args(argv)

    with common.work_dir(a, "t_bracket_ccx_") as base:
        if a.convergence:
            convergence(a, base)
            return 0
        res = solve(a.nx, a.ny_half, a.nz, base, a.refine, a.grade, a.ratio, a.h, a.F,
                    tuple(a.load_at), a.E, a.nu, a.ccx, a.elem, a.material, patch=a.patch,
                    web_height=a.web_height)
        report(res)
        if a.out:
            write_csv(a.out, res)
            print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
