#!/usr/bin/python3
r"""Independent CalculiX (ccx) reference for the curved-shell case (seed paper §7.2).

Geometry (our documented reading of the paper's figure, see tools/fea/README.md):
a cylindrical panel with its axis along x, cross-section in the y-z plane,
    X(x, theta) = (x, R cos theta, R sin theta),
    x in [0, L], L = 0.7907 m;  theta in [75 deg, 90 deg]  (arc R*pi/12),
thickness h = 0.1 m, E = 200e9 Pa, nu = 0.27, linear static.
  * straight edge theta = 75 deg (a generator) clamped,
  * straight edge theta = 90 deg (y = 0, z = R) free, with a uniform line load
    pz (global z, N per metre of edge; default -1e7),
  * curved ends x = 0 and x = L free.

Model (README, "Curved panel"): structured S8 shells (8-node, FULL integration)
on a (x, theta) grid, mid-side nodes on the arc, the hoop direction geometrically
graded towards the clamp; material "ps": engineering constants E1 = E2 = E3 = E,
nu12 = nu, nu13 = nu23 = 0 (ccx reads them in the shell-local frame, 3 = normal),
i.e. exact plane stress in the shell surface.  Why not the flat tool's isotropic
S8R: on the curved panel C3D20R's spurious through-thickness mode pollutes the
results as the mesh is refined (uy at the tip even changes sign for R = 1), and
isotropic S8 is 0.3 % too stiff (Poisson thickness locking).  ccx expands every
S8 into a layer of C3D20 bricks; we request the expanded 3D nodal results and
derive the shell kinematics from them (`extract_fields`).

Output CSV `x,theta_deg,y,z,ux,uy,uz,rx,ry,rz` on the regular corner grid
x = a L/nel_axial, theta = 75 + 15 b/nel_hoop deg, sorted by theta then x, all
vectors in GLOBAL axes.  Rotation convention: with the outward normal
n = (0, cos theta, sin theta) a fibre point at distance zeta along n moves by
u + zeta (r x n).  Then
    r_perp = n x (u_top - u_bot) / h            (in-surface part of r),
    r . n  = 1/2 (du_axial/ds_hoop - du_hoop/ds_axial)   (drilling, by finite
             differences of the mid-surface field; see README for the sign),
with e_axial = x^, e_hoop = (0, -sin theta, cos theta).
The drilling component is for reference only (ccx has no drilling DOF).

Reuses the ccx driver, the edge-load weights, the graded axis, the mesh lattice
and (for --flat-compare) the flat deck of flat_shell_ccx.py, imported as a module
(that file is unchanged); its .frd reader is generalised here to all blocks.

Committed references (about 1-1.5 min and 3.4 GB each on 2 cores):
    /usr/bin/python3 tools/fea/curved_panel_ccx.py --R 3 --refine 2 \
        --out tests/reference/curved_panel_R3_ccx.csv
    /usr/bin/python3 tools/fea/curved_panel_ccx.py --R 1 --refine 2 \
        --out tests/reference/curved_panel_R1_ccx.csv
Mesh study:      --convergence 10,20,30,40,60,60r2,80r2  (entries n, NAxNH, suffix rK)
Flat limit:      --R 1000 --arc 0.7853981634 --refine 2 --flat-compare
(write a negative load as --pz=-1e7).
"""

import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import flat_shell_ccx as fs  # noqa: E402

E_DEFAULT = 200e9
NU_DEFAULT = 0.27
L_DEFAULT = 0.7907
THETA_FREE_DEG = 90.0       # loaded free edge
SPAN_DEFAULT_DEG = 15.0     # clamp at 90 - 15 = 75 deg
# Clamp-side grading: geometric (ratio 1/2) refinement of the first hoop interval,
# as many levels as keep the smallest element >= GRADE_MIN_REL * h.  With S8 + ps
# it changes the results by < 1e-4 (README); it matters (and its sliver size is
# critical) only for the isotropic S8R option.
GRADE_MIN_REL = 1e-3


def auto_grade(d, h, rel=GRADE_MIN_REL, ratio=0.5):
    """Levels m such that d * ratio**m >= rel * h (d: first interval length)."""
    m = 0
    while d * ratio ** (m + 1) >= rel * h * (1 - 1e-9):
        m += 1
    return m


# --------------------------------------------------------------------------- mesh
class PanelMesh(fs.Mesh):
    """Structured 8-node shell mesh of the cylindrical panel.

    Lattice as in flat_shell_ccx.Mesh: i along x (xl), j along the hoop parameter
    t = theta - theta0 (yl, radians; t = 0 is the clamp).  Node number
    j*(2*nx+1) + i + 1.
    """

    def __init__(self, xc, tc, R, theta0):
        super().__init__(xc, tc)
        self.R = float(R)
        self.theta0 = float(theta0)

    def theta(self, j):
        return self.theta0 + self.yl[j]

    def pos(self, i, j):
        th = self.theta(j)
        return self.xl[i], self.R * math.cos(th), self.R * math.sin(th)

    def elements(self):
        e = 0
        for b in range(self.ny):
            for a in range(self.nx):
                e += 1
                i, j = 2 * a, 2 * b
                n = self.nid
                # Corner order 1 (x_i, t_j) -> 2 (x_i, t_j+1) -> 3 -> 4 (x_i+1, t_j):
                # (P2-P1) x (P4-P1) ~ e_hoop x e_axial = +n, the OUTWARD normal
                # (x, theta counter-clockwise would give the inward one).
                # Mid-side nodes 5 (1-2), 6 (2-3), 7 (3-4), 8 (4-1).
                yield e, (n(i, j), n(i, j + 2), n(i + 2, j + 2), n(i + 2, j),
                          n(i, j + 1), n(i + 1, j + 2), n(i + 2, j + 1), n(i + 1, j))


# --------------------------------------------------------------------------- deck
def local_frame(theta):
    """Columns: e_axial = x^, e_hoop = (0, -sin, cos), n = (0, cos, sin)."""
    c, s_ = math.cos(theta), math.sin(theta)
    return np.array([[1.0, 0.0, 0.0], [0.0, -s_, c], [0.0, c, s_]]).T


def stiffness_tensor(E, nu, material, theta):
    """Elasticity tensor D[i, j, k, l] in GLOBAL axes.

    iso: isotropic.  ps: 'plane-stress' material, transversely isotropic about
    the shell normal n(theta): in the local frame (axial, hoop, n)
      D1111 = D2222 = E/(1-nu^2), D1122 = nu E/(1-nu^2), D3333 = E,
      D1133 = D2233 = 0, D1212 = D1313 = D2323 = G = E/(2(1+nu)),
    i.e. engineering constants E1 = E2 = E3 = E, nu12 = nu, nu13 = nu23 = 0.  The
    in-surface stress-strain law is then exactly plane stress whatever the
    thickness strain, which removes the Poisson thickness locking of ccx's
    one-layer expansion (README); it is rotated to global axes with n(theta)
    (used to rebuild the brick forces in clamp_reaction)."""
    G = E / (2 * (1 + nu))
    D = np.zeros((3, 3, 3, 3))
    if material == "iso":
        lam = E * nu / ((1 + nu) * (1 - 2 * nu))
        d = np.eye(3)
        return (lam * np.einsum("ij,kl->ijkl", d, d)
                + G * (np.einsum("ik,jl->ijkl", d, d) + np.einsum("il,jk->ijkl", d, d)))
    Ep = E / (1 - nu ** 2)
    D[0, 0, 0, 0] = D[1, 1, 1, 1] = Ep
    D[0, 0, 1, 1] = D[1, 1, 0, 0] = nu * Ep
    D[2, 2, 2, 2] = E
    for a, b in ((0, 1), (0, 2), (1, 2)):
        D[a, b, a, b] = D[b, a, b, a] = D[a, b, b, a] = D[b, a, a, b] = G
    Q = local_frame(theta)  # Q[i, a] = (e_a)_i
    return np.einsum("ia,jb,kc,ld,abcd->ijkl", Q, Q, Q, Q, D)


def material_lines(E, nu, material):
    """*ELASTIC card (common.material_lines): iso, or ps = engineering constants
    E1 = E2 = E3 = E, nu12 = nu, nu13 = nu23 = 0, G12 = G13 = G23 = G, read by ccx in
    the shell-local frame (axis 3 = the normal): the plane-stress material about the
    local normal everywhere on the curved panel."""
    return common.material_lines(E, nu, material)


def row_thetas(mesh):
    """Hoop angle at the centre of every element row."""
    return mesh.theta0 + 0.5 * (mesh.yc[1:] + mesh.yc[:-1])


def write_deck(path, mesh, h, pz, E, nu, clamp_dofs=(1, 5), elem="S8", material="ps"):
    out = []
    out.append("** curved_panel_ccx.py: cylindrical panel, clamped generator, "
               f"line load on the free generator, {elem}, material {material}")
    out.append(f"** R={mesh.R} L={mesh.L} theta0={math.degrees(mesh.theta0)} deg "
               f"span={math.degrees(mesh.W)} deg h={h} E={E} nu={nu} pz={pz} "
               f"nel={mesh.nx}x{mesh.ny}")
    out.append("*NODE, NSET=NALL")
    for n, i, j in mesh.nodes():
        x, y, z = mesh.pos(i, j)
        out.append(f"{n}, {x:.15g}, {y:.15g}, {z:.15g}")
    out.append(f"*ELEMENT, TYPE={elem}, ELSET=EALL")
    for e, c in mesh.elements():
        out.append(f"{e}, " + ", ".join(str(k) for k in c))
    out.append("*NSET, NSET=CLAMP")
    out.extend(str(mesh.nid(i, 0)) for i in range(mesh.ni))
    out.append("*NSET, NSET=FREE")
    out.extend(str(mesh.nid(i, mesh.nj - 1)) for i in range(mesh.ni))
    out.append("*MATERIAL, NAME=MAT")
    out.extend(material_lines(E, nu, material))
    out.append("*SHELL SECTION, ELSET=EALL, MATERIAL=MAT")
    out.append(f"{h:.15g}")
    out.append("*STEP")
    out.append("*STATIC")
    # Clamp: see flat_shell_ccx.write_deck.  A translational SPC on a shell node
    # fixes the mean of the expanded fibre nodes, a rotational one becomes a mean
    # rotation MPC of the fibre about the GLOBAL axis.  At theta0 = 75 deg the
    # fibre n = (0, cos, sin) is tilted: DOF 4 (about x) constrains the relative
    # hoop motion of the fibre ends, DOF 5 (about y) their relative x motion
    # (x^ x n and y^ x n = (sin theta0, 0, 0) are independent), so 1-5 is a full
    # clamp; DOF 6 (about z) would only repeat DOF 5's constraint (README).
    out.append("*BOUNDARY")
    out.append(f"CLAMP, {clamp_dofs[0]}, {clamp_dofs[1]}, 0.0")
    out.append("*CLOAD")
    w = fs.edge_load_weights(mesh.xc)   # consistent weights along x, sum = L
    for i in range(mesh.ni):
        if pz != 0.0:
            out.append(f"{mesh.nid(i, mesh.nj - 1)}, 3, {pz * w[i]:.15g}")
    # expanded 3D results in the binary .frd (float32): displacements and nodal
    # forces RF (= internal force; at free nodes it equals the applied load)
    out.append("*NODE OUTPUT, OUTPUT=3D")
    out.append("U, RF")
    # ccx's own total: NOT the reaction for this curved clamp (see README)
    out.append("*NODE PRINT, NSET=CLAMP, TOTALS=ONLY")
    out.append("RF")
    out.append("*END STEP")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


# --------------------------------------------------------------------------- frd
def read_frd_results(path):
    """Binary .frd: coordinates and ALL nodal result blocks (common.read_frd_blocks):
    coords {nid: (x, y, z)} and {block name: {nid: values}}, e.g. DISP (3),
    STRESS (6: xx yy zz xy yz zx), FORC (3)."""
    return common.read_frd_blocks(path)


# --------------------------------------------------------------------------- post
def fibre_nodes(mesh):
    """{(i, j): (bottom, middle, top)} expanded node numbers at every lattice node
    (middle = None at mid-side nodes, where ccx's generated middle node is unused).
    ccx 2.20 numbering: the r-th defined shell node gets nk+3r+1, +2, +3."""
    nk = mesh.ni * mesh.nj
    out = {}
    for r, (n, i, j) in enumerate(mesh.nodes()):
        corner = i % 2 == 0 and j % 2 == 0
        out[(i, j)] = (nk + 3 * r + 1, nk + 3 * r + 2 if corner else None, nk + 3 * r + 3)
    return out


# C3D20 node natural coordinates (ccx/Abaqus order): corners 1-8 (bottom, top),
# mid-edges 9-12 (bottom), 13-16 (top), 17-20 (vertical edges)
_HEX20 = np.array([
    [-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
    [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1],
    [0, -1, -1], [1, 0, -1], [0, 1, -1], [-1, 0, -1],
    [0, -1, 1], [1, 0, 1], [0, 1, 1], [-1, 0, 1],
    [-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)


def _hex20_dN(xi):
    """Derivatives dN/d(xi, eta, zeta) of the 20 serendipity shape functions at xi
    (shape (20, 3))."""
    d = np.zeros((20, 3))
    for k, (a, b, c) in enumerate(_HEX20):
        x, y, z = xi
        if a != 0 and b != 0 and c != 0:
            s = a * x + b * y + c * z - 2
            fx, fy, fz = 1 + a * x, 1 + b * y, 1 + c * z
            d[k] = 0.125 * np.array([a * fy * fz * s + fx * fy * fz * a,
                                     b * fx * fz * s + fx * fy * fz * b,
                                     c * fx * fy * s + fx * fy * fz * c])
        elif a == 0:
            d[k] = 0.25 * np.array([-2 * x * (1 + b * y) * (1 + c * z),
                                    (1 - x * x) * b * (1 + c * z),
                                    (1 - x * x) * (1 + b * y) * c])
        elif b == 0:
            d[k] = 0.25 * np.array([a * (1 - y * y) * (1 + c * z),
                                    -2 * y * (1 + a * x) * (1 + c * z),
                                    (1 + a * x) * (1 - y * y) * c])
        else:
            d[k] = 0.25 * np.array([a * (1 + b * y) * (1 - z * z),
                                    (1 + a * x) * b * (1 - z * z),
                                    -2 * z * (1 + a * x) * (1 + b * y)])
    return d


def _gauss(n):
    p, w = np.polynomial.legendre.leggauss(n)
    return [(np.array([p[i], p[j], p[k]]), w[i] * w[j] * w[k])
            for i in range(n) for j in range(n) for k in range(n)]


def hex20_internal_force(X, u, D, ngauss):
    """f = K u of one C3D20 (ngauss = 3) / C3D20R (ngauss = 2) brick, linear
    elasticity with the global tensor D; X, u: (20, 3) in the _HEX20 node order."""
    f = np.zeros((20, 3))
    for xi, w in _gauss(ngauss):
        dN = _hex20_dN(xi)
        J = X.T @ dN                       # J[i, a] = dX_i / dxi_a
        G = dN @ np.linalg.inv(J)          # G[k, i] = dN_k / dX_i
        grad = u.T @ G                     # grad[i, j] = du_i / dX_j
        eps = 0.5 * (grad + grad.T)
        sig = np.einsum("ijkl,kl->ij", D, eps)
        f += (G @ sig) * (w * abs(np.linalg.det(J)))
    return f


def clamp_reaction(mesh, coords, disp, E, nu, elem, material):
    """Reaction at the clamp, recomputed from the expanded bricks of the first
    element row: r = sum over the clamp-line fibre nodes of the element internal
    forces K_e u_e (no load acts there, so this is the support reaction), with
    the brick stiffness rebuilt here (C3D20 for S8, C3D20R for S8R, the same
    material tensor as the deck's first element row) from ccx's
    expanded node coordinates and displacements.  Brick connectivity: the shell
    element's corner/mid-side nodes -> bottom/top nodes, corner middle nodes ->
    the vertical mid-edge nodes 17-20.  Also returns the moment of r about the
    global x axis, sum (y f_z - z f_y), which must vanish: the applied load acts
    on the line y = 0, z = R, and the load's moment about the x axis is R*F_y = 0.
    ccx's own RF at these nodes is NOT the reaction for
    this curved clamp (README)."""
    fib = fibre_nodes(mesh)
    ng = 3 if elem == "S8" else 2
    D = stiffness_tensor(E, nu, material, row_thetas(mesh)[0])   # first row's material
    F = np.zeros(3)
    Mx = 0.0
    for e, c in mesh.elements():
        # first row of elements only: those whose nodes include lattice j = 0
        ij = [(n - 1) % mesh.ni for n in c], [(n - 1) // mesh.ni for n in c]
        if min(ij[1]) != 0:
            continue
        lat = list(zip(*ij))
        # corner order of PanelMesh.elements: (i,j), (i,j+2), (i+2,j+2), (i+2,j)
        bot = [fib[p][0] for p in lat]
        top = [fib[p][2] for p in lat]
        mid = [fib[p][1] for p in lat[:4]]
        ids = bot[:4] + top[:4] + bot[4:] + top[4:] + mid
        X = np.array([coords[k] for k in ids])
        u = np.array([disp[k] for k in ids], float)
        f = hex20_internal_force(X, u, D, ng)
        for k, nid in enumerate(ids):
            if (nid - mesh.ni * mesh.nj - 1) // 3 in _clamp_ranks(mesh):
                F += f[k]
                Mx += X[k, 1] * f[k, 2] - X[k, 2] * f[k, 1]
    return F, Mx


def _clamp_ranks(mesh):
    if getattr(mesh, "_clamp_ranks", None) is None:
        mesh._clamp_ranks = {r for r, (n, i, j) in enumerate(mesh.nodes()) if j == 0}
    return mesh._clamp_ranks


def rf_sums(mesh, blocks):
    """ccx's nodal forces RF (= internal forces; at free nodes = applied load)
    summed over the expanded fibre nodes of the clamp line, the loaded edge and
    all others."""
    fib = fibre_nodes(mesh)
    rf = blocks["FORC"]
    sums = {"clamp": np.zeros(3), "loaded edge": np.zeros(3), "rest": np.zeros(3)}
    for (i, j), ids in fib.items():
        key = "clamp" if j == 0 else "loaded edge" if j == mesh.nj - 1 else "rest"
        for nid in ids:
            if nid is not None:
                sums[key] += rf[nid]
    return sums


def extract_fields(mesh, h, coords, disp):
    """Mid-surface u and the fibre difference d = u_top - u_bot at the corner nodes.

    Expanded nodes: the r-th defined shell node (0-based, increasing node number)
    gets nk+3r+1, +2, +3 = bottom, middle, top along ccx's shell normal (ccx 2.20,
    see README).  This numbering is used here and verified geometrically: the
    middle node must coincide with the shell node and top - bottom must be h times
    the analytic outward normal n = (0, cos theta, sin theta) (the element order
    makes ccx's normal outward).  Returns U, D [b, a, 3] (b: hoop, a: axial) and
    diagnostics."""
    nx, ny = mesh.nx, mesh.ny
    nk = mesh.ni * mesh.nj
    rank = {n: r for r, (n, _, _) in enumerate(mesh.nodes())}
    shape = (ny + 1, nx + 1)
    U = np.zeros(shape + (3,))
    Ut = np.zeros(shape + (3,))
    Ub = np.zeros(shape + (3,))
    dev_mid, dev_fibre = 0.0, 0.0
    for b in range(ny + 1):
        for a in range(nx + 1):
            i, j = 2 * a, 2 * b
            r = rank[mesh.nid(i, j)]
            nb, nm, nt = nk + 3 * r + 1, nk + 3 * r + 2, nk + 3 * r + 3
            X = np.array(mesh.pos(i, j))
            th = mesh.theta(j)
            nrm = np.array([0.0, math.cos(th), math.sin(th)])
            dev_mid = max(dev_mid, np.abs(np.array(coords[nm]) - X).max())
            fib = np.array(coords[nt]) - np.array(coords[nb])
            dev_fibre = max(dev_fibre, np.abs(fib - h * nrm).max())
            U[b, a] = disp[nm]
            Ut[b, a] = disp[nt]
            Ub[b, a] = disp[nb]
    if dev_mid > 1e-9 or dev_fibre > 1e-4 * h:
        raise RuntimeError("expanded-node numbering/geometry not as expected: "
                           f"mid offset {dev_mid:.3e}, fibre deviation {dev_fibre:.3e}")
    diag = {"expanded nodes: max|X_mid - X| [m]": dev_mid,
            "expanded nodes: max|(X_top - X_bot) - h n| [m]": dev_fibre,
            "FE mesh: max|u_mid-(u_top+u_bot)/2| (x,y,z)":
                np.abs(U - 0.5 * (Ut + Ub)).max(axis=(0, 1))}
    return U, Ut - Ub, Ut, Ub, diag


def rotations(U, D, h, xg, thg, R):
    """Global rotation vector on a tensor grid (U[b, a] at x = xg[a], theta = thg[b]).

    r_perp = n x D / h.  Drilling r_n = 1/2 (du_axial/ds_hoop - du_hoop/ds_axial),
    ds_axial = dx, ds_hoop = R dtheta, u_axial = ux, u_hoop = u . e_hoop; second-
    order finite differences (central inside, one-sided at the edges).  Note the
    sign: (e_axial, e_hoop, n) is LEFT-handed (e_axial x e_hoop = -n), so the
    right-handed formula 1/2 (d u_2/ds_1 - d u_1/ds_2) with (1, 2) = (hoop,
    axial) applies; it reproduces r . n exactly for rigid rotations (README)."""
    c = np.cos(thg)[:, None]
    s = np.sin(thg)[:, None]
    nrm = np.stack([np.zeros_like(c + 0 * xg), c + 0 * xg, s + 0 * xg], axis=-1)
    r_perp = np.cross(nrm, D) / h
    u_ax = U[..., 0]
    u_ho = -U[..., 1] * s + U[..., 2] * c
    dax_dsho = np.gradient(u_ax, R * thg, axis=0, edge_order=2)
    dho_dsax = np.gradient(u_ho, xg, axis=1, edge_order=2)
    r_n = 0.5 * (dax_dsho - dho_dsax)
    r = r_perp + r_n[..., None] * nrm
    return r, r_perp, r_n


def write_csv(path, res):
    """Rows sorted by theta then x."""
    U, r = res["U"], res["r"]
    xg, thg, R = res["xg"], res["thg"], res["R"]
    common.write_table(
        path, ["x", "theta_deg", "y", "z", "ux", "uy", "uz", "rx", "ry", "rz"],
        (((xg[a], math.degrees(th), R * math.cos(th), R * math.sin(th)),
          (U[b, a, 0], U[b, a, 1], U[b, a, 2], r[b, a, 0], r[b, a, 1], r[b, a, 2]))
         for b, th in enumerate(thg) for a in range(len(xg))))


# --------------------------------------------------------------------------- driver
def theta_span(a):
    """Hoop span [rad]: --arc (arc length, m) overrides --span-deg."""
    return a.arc / a.R if a.arc else math.radians(a.span_deg)


def solve(R, h, pz, nax, nho, workdir, L=L_DEFAULT, span=math.radians(SPAN_DEFAULT_DEG),
          E=E_DEFAULT, nu=NU_DEFAULT, ccx="ccx", refine=1, grade=None,
          ratio=0.5, clamp_dofs=(1, 5), job="curved_panel", grade_min_rel=GRADE_MIN_REL,
          elem="S8", material="ps"):
    """grade None: auto_grade (smallest clamp element about grade_min_rel * h)."""
    theta0 = math.radians(THETA_FREE_DEG) - span
    if grade is None:
        grade = auto_grade(R * span / (nho * refine), h, grade_min_rel, ratio)
    xc = fs.graded_axis(nax * refine, L, 0, 0, ratio)
    tc = fs.graded_axis(nho * refine, span, grade, 0, ratio)
    mesh = PanelMesh(xc, tc, R, theta0)
    write_deck(os.path.join(workdir, job + ".inp"), mesh, h, pz, E, nu, clamp_dofs, elem, material)
    dt = fs.run_ccx(workdir, job, ccx)
    coords, blocks = read_frd_results(os.path.join(workdir, job + ".frd"))
    U, D, Ut, Ub, diag = extract_fields(mesh, h, coords, blocks["DISP"])
    rf = fs.read_rf_totals(os.path.join(workdir, job + ".dat"))
    gx = [int(np.argmin(np.abs(xc - k * L / nax))) for k in range(nax + 1)]
    gt = [int(np.argmin(np.abs(tc - k * span / nho))) for k in range(nho + 1)]
    assert np.allclose(xc[gx], np.arange(nax + 1) * L / nax, atol=1e-12)
    assert np.allclose(tc[gt], np.arange(nho + 1) * span / nho, atol=1e-14)
    sub = np.ix_(gt, gx)
    xg = np.arange(nax + 1) * L / nax
    xg[-1] = L
    thg = theta0 + np.arange(nho + 1) * span / nho
    thg[-1] = math.radians(THETA_FREE_DEG)
    eq = rf_sums(mesh, blocks), clamp_reaction(mesh, coords, blocks["DISP"], E, nu, elem,
                                                  material)
    # rotations on the regular output grid (as in the flat tool: differencing
    # across the clamp slivers would amplify their spurious in-plane mode)
    r, r_perp, r_n = rotations(U[sub], D[sub], h, xg, thg, R)
    diag["output grid: max|u_mid-(u_top+u_bot)/2| (x,y,z)"] = \
        np.abs(U[sub] - 0.5 * (Ut[sub] + Ub[sub])).max(axis=(0, 1))
    diag["output grid: max|D.n - 0| (thickness change) [m]"] = np.abs(
        D[sub][..., 1] * np.cos(thg)[:, None] + D[sub][..., 2] * np.sin(thg)[:, None]).max()
    return dict(mesh=mesh, nax=nax, nho=nho, U=U[sub], D=D[sub], r=r, r_perp=r_perp,
                r_n=r_n, xg=xg, thg=thg, R=R, L=L, span=span, h=h, pz=pz, E=E, nu=nu,
                diag=diag, rf=rf, eq=eq, time=dt, nx_fe=mesh.nx, ny_fe=mesh.ny,
                grade=grade, smallest=R * (tc[1] - tc[0]), elem=elem, material=material)


def tip(res):
    """Values at (x, theta) = (L/2, 90 deg) (nel_axial even) or the mean of the
    two nearest nodes."""
    n = res["nax"]
    U, r = res["U"], res["r"]
    if n % 2 == 0:
        return U[-1, n // 2], r[-1, n // 2]
    return 0.5 * (U[-1, n // 2] + U[-1, n // 2 + 1]), 0.5 * (r[-1, n // 2] + r[-1, n // 2 + 1])


def strip_estimates(R, span, h, pz, E, nu):
    """Unit-width estimates of the tip deflection in z (positive = along pz).

    Straight cantilever of length a = R*span: pz a^3/(3 E* I) + pz a/(ks G h).
    Curved cantilever (circular arc, clamp at angle beta = span from the tip,
    vertical tip load F = pz), Castigliano with psi measured from the tip:
    M = F R sin(psi), N = F sin(psi) (tangential), V = F cos(psi):
      uz = F R^3 (beta/2 - sin 2beta/4)/(E* I) + F R (beta/2 - sin 2beta/4)/(E* h)
           + F R (beta/2 + sin 2beta/4)/(ks G h),
      uy = F R^3 (1 - cos beta)^2/(2 E* I) - F R sin^2 beta/(2 E* h)
           + F R sin^2 beta/(2 ks G h)
    (uy positive along +y, i.e. towards the clamp side)."""
    b = span
    I = h ** 3 / 12.0
    G = E / (2 * (1 + nu))
    out = {}
    for tag, Em in (("E'=E/(1-nu^2)", E / (1 - nu ** 2)), ("E", E)):
        for ks in (1.0, 5.0 / 6.0):
            a = R * b
            straight = pz * a ** 3 / (3 * Em * I) + pz * a / (ks * G * h)
            sb = b / 2 - math.sin(2 * b) / 4
            cb = b / 2 + math.sin(2 * b) / 4
            curved = pz * R ** 3 * sb / (Em * I) + pz * R * sb / (Em * h) + pz * R * cb / (ks * G * h)
            s2 = math.sin(b) ** 2 / 2
            uy = (pz * R ** 3 * (1 - math.cos(b)) ** 2 / (2 * Em * I) - pz * R * s2 / (Em * h)
                  + pz * R * s2 / (ks * G * h))
            out[(tag, ks)] = dict(straight=straight, curved=curved, uy=uy,
                                  straight_bend=pz * a ** 3 / (3 * Em * I),
                                  curved_bend=pz * R ** 3 * sb / (Em * I))
    return out


def report(res):
    (ux, uy, uz), (rx, ry, rz) = tip(res)
    R, L, span, h, pz, E, nu = (res[k] for k in ("R", "L", "span", "h", "pz", "E", "nu"))
    print(f"R={R} L={L} theta in [{math.degrees(math.radians(90) - span):.6g}, 90] deg "
          f"(arc {R * span:.6g} m) h={h} pz={pz} E={E:.4g} nu={nu}")
    print(f"output grid {res['nax']}x{res['nho']}, FE mesh {res['nx_fe']}x{res['ny_fe']} {res['elem']}, material {res['material']} "
          f"(grade {res['grade']}, smallest clamp element {res['smallest']:.3e} m), "
          f"ccx time {res['time']:.1f} s")
    print(f"(L/2, 90deg): ux = {ux:.7e}  uy = {uy:.7e}  uz = {uz:.7e}")
    print(f"              rx = {rx:.7e}  ry = {ry:.7e}  rz = {rz:.7e}")
    U, r = res["U"], res["r"]
    # equilibrium
    sums, (Fr, Mr) = res["eq"]
    print(f"  applied load: (0, 0, {pz * L:.7e}) N")
    for kk, v in sums.items():
        print(f"  ccx nodal forces RF summed over the {kk:11s} fibre nodes: "
              f"({v[0]:.6e}, {v[1]:.6e}, {v[2]:.7e})")
    lever = R * math.cos(math.radians(90) - span)
    print(f"  clamp reaction from the rebuilt bricks K_e u_e: ({Fr[0]:.4e}, {Fr[1]:.4e}, "
          f"{Fr[2]:.7e}) N, F_z/(-applied) - 1 = {Fr[2] / (-pz * L) - 1:.2e}; "
          f"moment about the x axis M_x = {Mr:.4e} N m = {Mr / (Fr[2] * lever):.2e} of "
          f"F_z * y_clamp ({Fr[2] * lever:.4e})")
    if res["rf"] is not None:
        print(f"  [ccx *NODE PRINT TOTALS at the clamp (not the reaction here, see README): "
              f"{res['rf']}]")
    print(f"  clamp row theta0: max|u| = {np.abs(U[0]).max():.3e} m, "
          f"max|r_perp| = {np.abs(res['r_perp'][0]).max():.3e} rad "
          f"(interior max|r_perp| = {np.abs(res['r_perp']).max():.3e})")
    # symmetry about x = L/2: ux, ry, rz antisymmetric; uy, uz, rx symmetric
    print("  symmetry about x = L/2, max|f(x) -/+ f(L-x)| / max|f|:")
    names = ["ux", "uy", "uz", "rx", "ry", "rz"]
    F = np.concatenate([U, r], axis=-1)
    sgn = [-1, 1, 1, 1, -1, -1]
    for k, nm in enumerate(names):
        d = np.abs(F[..., k] - sgn[k] * F[:, ::-1, k]).max()
        m = np.abs(F[..., k]).max()
        kind = "anti" if sgn[k] < 0 else "sym "
        print(f"    {nm} ({kind}): {d / m if m else 0:.3e}  (max|{nm}| = {m:.4e})")
    # consistency: in-surface rotation vs slope of the normal displacement
    thg = res["thg"]
    c, s = np.cos(thg)[:, None], np.sin(thg)[:, None]
    un = U[..., 1] * c + U[..., 2] * s
    uho = -U[..., 1] * s + U[..., 2] * c
    # Kirchhoff: the normal turns by -(d u_n/ds_hoop - u_hoop/R) e_hoop, and the
    # fibre moves by zeta (r x n) with (r_axial e_axial) x n = r_axial e_hoop, so
    # r . e_axial = rx = -(d u_n/ds_hoop - u_hoop/R) (+ transverse shear strain)
    dun = np.gradient(un, R * thg, axis=0, edge_order=2)
    beta = dun - uho / R
    k = res["nax"] // 2
    print(f"  check rx = -(d u_n/ds_hoop - u_hoop/R) (Kirchhoff + shear) at (L/2, 90): "
          f"rx = {r[-1, k, 0]:.6e}, Kirchhoff = {-beta[-1, k]:.6e}")
    mid = len(thg) // 2
    print(f"  same at (L/2, theta mid): rx = {r[mid, k, 0]:.6e}, Kirchhoff = {-beta[mid, k]:.6e}")
    est = strip_estimates(R, span, h, pz, E, nu)
    print("  unit-width strip estimates of uz at the free edge (FEA uz / estimate):")
    for (tag, ks), v in est.items():
        print(f"    {tag:14s} ks={ks:.4g}: straight a=R*span {v['straight']:.6e} "
              f"({uz / v['straight']:.4f});  curved arc {v['curved']:.6e} "
              f"({uz / v['curved']:.4f});  curved uy {v['uy']:.5e} ({uy / v['uy']:.4f})")
    for kk, v in res["diag"].items():
        print(f"  {kk}: {v}")


def flat_compare(a, base, res):
    """The equivalent flat plate (arc length x L) solved with flat_shell_ccx's deck:
    clamp x = 0, load pz at x = arc, y in [0, L]."""
    arc = res["R"] * res["span"]
    wd = os.path.join(base, "flat")
    os.makedirs(wd, exist_ok=True)
    yc = fs.graded_axis(a.nel_axial * a.refine, res["L"], 0, 0, a.ratio)
    (ux, uy, uz), (rx, ry, rz) = tip(res)
    jm = int(np.argmin(np.abs(yc - res["L"] / 2)))
    # the flat tool's own model (isotropic S8R, its validated grading), and S8 with
    # this tool's grading, isotropic and with the ps material
    for elem, mat, grade in (("S8R", "iso", fs.GRADE_DEFAULT), ("S8", "iso", res["grade"]),
                             ("S8", "ps", res["grade"])):
        xc = fs.graded_axis(a.nel_hoop * a.refine, arc, grade, 0, a.ratio)
        mesh = fs.Mesh(xc, yc)
        fs.write_deck(os.path.join(wd, "flat.inp"), mesh, a.h, 0.0, a.pz, a.E, a.nu)
        txt = open(os.path.join(wd, "flat.inp")).read()
        txt = txt.replace("*ELEMENT, TYPE=S8R,", f"*ELEMENT, TYPE={elem},")
        txt = txt.replace("\n".join(material_lines(a.E, a.nu, "iso")),
                          "\n".join(material_lines(a.E, a.nu, mat)))
        open(os.path.join(wd, "flat.inp"), "w").write(txt)
        fs.run_ccx(wd, "flat", a.ccx)
        coords, disp = fs.read_frd_binary(os.path.join(wd, "flat.frd"))
        U, frx, fry, frz, diag, Ut, Ub = fs.extract_fields(mesh, a.h, coords, disp)
        # flat frame: x_flat = arc from the clamp (-y near 90 deg), y_flat = axial x,
        # z_flat = z: the bending rotation ry_flat corresponds to rx of the panel
        print(f"flat plate {arc:.6g} x {res['L']} (flat_shell_ccx deck, {elem} {mat}, FE "
              f"{mesh.nx}x{mesh.ny}): uz(free edge, mid) = {U[jm, -1, 2]:.7e}, "
              f"bending rotation = {fry[jm, -1]:.7e};  curved R={res['R']} ({res['elem']} "
              f"{res['material']}): "
              f"uz = {uz:.7e}, rx = {rx:.7e};  ratios uz {uz / U[jm, -1, 2]:.6f}, "
              f"rotation {rx / fry[jm, -1]:.6f}")


def parse_mesh_list(s, refine=1):
    """'10,20,60r2,40x20' -> [(nax, nho, refine)]; 'rK' overrides --refine."""
    out = []
    for e in s.split(","):
        e = e.strip().lower()
        r = refine
        if "r" in e:
            e, rr = e.split("r")
            r = int(rr)
        if "x" in e:
            p, q = e.split("x")
            out.append((int(p), int(q), r))
        else:
            out.append((int(e), int(e), r))
    return out


def convergence(a, base):
    rows, fields = [], []
    meshes = parse_mesh_list(a.convergence, a.refine)
    for nax, nho, rf_ in meshes:
        wd = os.path.join(base, f"m{nax}x{nho}r{rf_}")
        os.makedirs(wd, exist_ok=True)
        res = solve(a.R, a.h, a.pz, nax, nho, wd, a.L, theta_span(a), a.E, a.nu, a.ccx,
                    rf_, a.grade, a.ratio, tuple(a.clamp_dofs), grade_min_rel=a.grade_min_rel,
                    elem=a.elem, material=a.material)
        (ux, uy, uz), (rx, ry, rz) = tip(res)
        Fz = res["eq"][1][0][2]
        rows.append((nax, nho, uy, uz, rx, res["time"], res["nx_fe"], res["ny_fe"], rf_,
                     res["grade"], Fz / (-a.pz * a.L) - 1))
        print(f"{nax}x{nho} refine {rf_} (FE {res['nx_fe']}x{res['ny_fe']}, grade "
              f"{res['grade']})  uy={uy:.7e}  uz={uz:.7e}  rx={rx:.7e}  ry={ry:.3e}  "
              f"reaction Fz/(-applied)-1={rows[-1][-1]:.1e}  ({res['time']:.1f} s)", flush=True)
        fields.append((nax, nho, np.concatenate([res["U"], res["r"]], axis=-1), rf_))
    ref = rows[-1]
    print(f"\nR={a.R}; values at (L/2, 90 deg), relative to the last mesh:")
    print("| output grid | refine | FE mesh | uy | uz | rx | d uy | d uz | d rx | ccx s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for q in rows:
        print(f"| {q[0]}x{q[1]} | {q[8]} | {q[6]}x{q[7]} | {q[2]:.7e} | {q[3]:.7e} | "
              f"{q[4]:.7e} | {(q[2] / ref[2] - 1) * 100:+.4f}% | "
              f"{(q[3] / ref[3] - 1) * 100:+.4f}% | {(q[4] / ref[4] - 1) * 100:+.4f}% | "
              f"{q[5]:.0f} |")
    a0, h0 = fields[0][0], fields[0][1]
    if all(f[0] % a0 == 0 and f[1] % h0 == 0 for f in fields):
        # (also printed: the same excluding the two output rows next to the clamp)
        names = ["ux", "uy", "uz", "rx", "ry", "rz"]
        fa, fh, fr, _ = fields[-1]
        fr = fr[::fh // h0, ::fa // a0]
        print(f"\nfield differences vs {fa}x{fh} on the {a0}x{h0} grid, "
              "max|diff| / max|ref| per column:")
        print("| grid | " + " | ".join(names) + " |")
        print("|---" * (len(names) + 1) + "|")
        for na, nh, f, rr in fields[:-1]:
            lab = f" r{rr}"
            fc = f[::nh // h0, ::na // a0]
            d = [np.abs(fc[..., k] - fr[..., k]).max() / np.abs(fr[..., k]).max()
                 for k in range(6)]
            print(f"| {na}x{nh}{lab} | " + " | ".join(f"{v:.2e}" for v in d) + " |")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--R", type=float, default=3.0, help="radius [m] (3)")
    p.add_argument("--h", type=float, default=0.1, help="thickness [m] (0.1)")
    p.add_argument("--pz", type=float, default=-1e7,
                   help="line load on the free edge, global z [N/m] (-1e7)")
    p.add_argument("--L", type=float, default=L_DEFAULT, help="axial length [m] (0.7907)")
    p.add_argument("--span-deg", type=float, default=SPAN_DEFAULT_DEG,
                   help="hoop span [deg], clamp at 90 - span (15)")
    p.add_argument("--arc", type=float, default=None,
                   help="hoop arc length [m]; overrides --span-deg (span = arc/R), "
                   "for the flat limit at large R")
    p.add_argument("--nel-axial", type=int, default=60, help="output intervals in x (60)")
    p.add_argument("--nel-hoop", type=int, default=60, help="output intervals in theta (60)")
    p.add_argument("--refine", type=int, default=1,
                   help="FE elements per output interval (1)")
    p.add_argument("--grade", type=int, default=None,
                   help="geometric refinement levels towards the clamp (default: auto, "
                   "smallest element >= grade-min-rel * h); 0 = uniform")
    p.add_argument("--grade-min-rel", type=float, default=GRADE_MIN_REL,
                   help="auto grading: smallest clamp element / h (%g)" % GRADE_MIN_REL)
    p.add_argument("--ratio", type=float, default=0.5, help="grading ratio (0.5)")
    p.add_argument("--clamp-dofs", type=int, nargs=2, default=[1, 5],
                   metavar=("FIRST", "LAST"), help="*BOUNDARY DOF range at the clamp (1 5)")
    p.add_argument("--elem", default="S8", choices=["S8", "S8R"],
                   help="shell element (S8: full integration, default; S8R is NOT "
                   "reliable on this curved panel, see README)")
    p.add_argument("--material", default="ps", choices=["ps", "iso"],
                   help="ps: plane-stress transversely isotropic (default), iso: "
                   "isotropic (Poisson thickness locking, README)")
    p.add_argument("--E", type=float, default=E_DEFAULT, help="Young's modulus (200e9)")
    p.add_argument("--nu", type=float, default=NU_DEFAULT, help="Poisson ratio (0.27)")
    p.add_argument("--out", help="CSV to write")
    common.add_work_args(p)
    p.add_argument("--convergence", help="comma-separated meshes n, NAxNH, optional suffix rK (refine K): mesh study")
    p.add_argument("--flat-compare", action="store_true",
                   help="also solve the equivalent flat plate (arc x L) with the flat deck")
    a = p.parse_args(argv)

    with common.work_dir(a, "curved_panel_ccx_") as base:
        if a.convergence:
            convergence(a, base)
            return 0
        res = solve(a.R, a.h, a.pz, a.nel_axial, a.nel_hoop, base, a.L, theta_span(a),
                    a.E, a.nu, a.ccx, a.refine, a.grade, a.ratio, tuple(a.clamp_dofs),
                    grade_min_rel=a.grade_min_rel, elem=a.elem,
                    material=a.material)
        report(res)
        if a.flat_compare:
            flat_compare(a, base, res)
        if a.out:
            write_csv(a.out, res)
            print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
