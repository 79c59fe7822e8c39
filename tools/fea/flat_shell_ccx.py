#!/usr/bin/python3
r"""Independent CalculiX (ccx) reference for the flat-shell case (seed paper §7.1).

Square plate in the x-y plane, x in [0, L], y in [0, W] (L = W = 1 m), thickness h,
E = 200e9 Pa, nu = 0.45, linear static.
  * left edge x = 0 clamped (displacements and rotations zero),
  * right edge x = L carries a uniform line load px (+x) and pz (z), in N per metre
    of edge length.

The plate is meshed with a structured grid of S8R shells (8-node, quadratic, reduced
integration).  CalculiX has no genuine S8R shell formulation: every S8R is expanded
internally into one layer of C3D20R bricks (3 nodes through the thickness at the
element corners, 2 at the mid-side nodes).  We therefore ask for the expanded 3D
results (*NODE OUTPUT, OUTPUT=3D) and derive the shell kinematics from them; see
`extract_fields` for the definitions and tools/fea/README.md for the checks.

The FE mesh is the regular output grid x, y = k/nel (optionally split `--refine`
times) plus a geometric refinement (`--grade` levels, ratio 1/2) of the first
interval next to the clamp: with a uniform mesh the clamped edge costs an
O(element size) error (about 3 % in uz_tip at nel = 20, for both thicknesses).
The CSV holds the (nel+1)^2 regular-grid corner nodes only.

Run with /usr/bin/python3 (numpy only).  The committed references:
    /usr/bin/python3 tools/fea/flat_shell_ccx.py --h 0.1 --px 1e7 --pz=-1e7 \
        --nel 80 --refine 2 --out tests/reference/flat_shell_L10_ccx.csv
    /usr/bin/python3 tools/fea/flat_shell_ccx.py --h 0.01 --px 1e2 --pz=-1e2 \
        --nel 80 --refine 2 --out tests/reference/flat_shell_L100_ccx.csv
(a negative load needs the --pz=-1e7 form).
Mesh study (tip values and field differences):
    /usr/bin/python3 tools/fea/flat_shell_ccx.py --convergence 20,40,60,80

Stress resultants (--resultants CSV): the deck also asks for the expanded nodal stresses
(*ELEMENT OUTPUT, OUTPUT=3D, S), and N11 N22 N12 M11 M22 M12 Q1 Q2 (1 = x, 2 = y, normal
+z; M = int s z dz, Q_a = int s_a3 dz) are the through-thickness integrals at each corner
fibre (extract_resultants), written on the same corner grid as the displacement CSV:
    /usr/bin/python3 tools/fea/flat_shell_ccx.py --h 0.1 --px 1e7 --pz=-1e7 --nel 80 \
        --refine 2 --resultants tests/reference/flat_shell_L10_ccx_resultants.csv
    /usr/bin/python3 tools/fea/flat_shell_ccx.py --h 0.01 --px 1e2 --pz=-1e2 --nel 80 \
        --refine 2 --resultants tests/reference/flat_shell_L100_ccx_resultants.csv
Checks of the signs and factors (measured with ccx 2.20):
  * closed form (--strip-check: the same plate with nu = 0 is a cantilever strip of unit
    width, pointwise N11 = px, M11 = -pz (L - x), Q1 = pz, the rest 0): at nel 20,
    refine 1, h = 0.1, px = 1e7, pz = -1e7 the largest deviations over x in [0.1, 0.9]
    are N11 4.0e-5 |px|, M11 5.6e-6 |pz| L, Q1 4.0e-5 |pz|, the other five < 1e-11
    (< 3e-11 at all nodes);
  * statics of the cuts x = 0, 1/4, 1/2, 3/4 of the nu = 0.45 plate (printed with every
    --resultants run): int N11 dy = px W, int M11 dy = -pz W (L - x), int Q1 dy = pz W
    to 4e-5, 6e-6 and 4e-5 (L10 and L100, committed mesh); |int N12 dy| <= 3e-9 px W;
  * the 4e-5 in N and Q is ccx's, not the integration's: in uniform tension (nu = 0, pz = 0)
    the displacement is exact (ux = px L/(E h)) and so are the integration-point stresses
    (*EL PRINT: 1.000000e8 Pa), but the node-extrapolated C3D20R stresses are 0.99996 of
    that (C3D20: 1.00005), for a shell and for a genuine C3D20R solid alike, independent of
    load and h (presumably rounded extrapolation coefficients; not traced in the ccx
    source).  Not corrected here; it is far below the PD differences;
  * the stresses extrapolated to the corner fibres are linear in z (the 2-point rule
    through the thickness): max|s_mid - (s_top + s_bot)/2| <= 5e-8 max|s|.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
# the shared ccx helpers (tools/fea/common.py); re-exported under their old names, which
# the other scripts use as fs.graded_axis, fs.run_ccx, fs.read_frd_blocks, ...
import common  # noqa: E402
from common import (edge_load_weights, graded_axis, material_lines, read_frd_binary,  # noqa: E402,F401
                    read_frd_blocks, read_rf_totals, run_ccx, write_table)

E_DEFAULT = 200e9
NU_DEFAULT = 0.45
# Geometric mesh grading towards the clamp (see README: with a uniform mesh the
# clamped edge gives an O(element size) error, ~3 % in uz_tip at nel = 20).
GRADE_DEFAULT = 10


# --------------------------------------------------------------------------- mesh
class Mesh:
    """Structured S8R mesh: element corner lines x = xc[a], y = yc[b].

    The node lattice has 2*nx+1 by 2*ny+1 positions (corner lines plus the
    mid-points between them); lattice point (i, j) with i and j both odd is an
    element centre and not a node (S8 is serendipity).  Node number =
    j*(2*nx+1) + i + 1; corner (a, b) is lattice point (2a, 2b).
    """

    def __init__(self, xc, yc):
        self.xc = np.asarray(xc, float)
        self.yc = np.asarray(yc, float)
        self.nx, self.ny = len(self.xc) - 1, len(self.yc) - 1
        self.L, self.W = self.xc[-1] - self.xc[0], self.yc[-1] - self.yc[0]
        self.ni, self.nj = 2 * self.nx + 1, 2 * self.ny + 1
        self.xl = np.empty(self.ni)
        self.xl[0::2] = self.xc
        self.xl[1::2] = 0.5 * (self.xc[1:] + self.xc[:-1])
        self.yl = np.empty(self.nj)
        self.yl[0::2] = self.yc
        self.yl[1::2] = 0.5 * (self.yc[1:] + self.yc[:-1])

    def nid(self, i, j):
        return j * self.ni + i + 1

    def xy(self, i, j):
        return self.xl[i], self.yl[j]

    def nodes(self):
        for j in range(self.nj):
            for i in range(self.ni):
                if i % 2 == 1 and j % 2 == 1:
                    continue
                yield self.nid(i, j), i, j

    def elements(self):
        e = 0
        for b in range(self.ny):
            for a in range(self.nx):
                e += 1
                i, j = 2 * a, 2 * b
                n = self.nid
                # corners counter-clockwise seen from +z -> shell normal n = +z;
                # then mid-side nodes 5 (1-2), 6 (2-3), 7 (3-4), 8 (4-1).
                yield e, (n(i, j), n(i + 2, j), n(i + 2, j + 2), n(i, j + 2),
                          n(i + 1, j), n(i + 2, j + 1), n(i + 1, j + 2), n(i, j + 1))


# --------------------------------------------------------------------------- deck
def plate_mesh_lines(mesh):
    """The deck's *NODE (NALL, z = 0), *ELEMENT (S8R, EALL) and the clamp's *NSET LEFT (x = 0)."""
    out = ["*NODE, NSET=NALL"]
    for n, i, j in mesh.nodes():
        x, y = mesh.xy(i, j)
        out.append(f"{n}, {x:.15g}, {y:.15g}, 0.0")
    out.append("*ELEMENT, TYPE=S8R, ELSET=EALL")
    for e, c in mesh.elements():
        out.append(f"{e}, " + ", ".join(str(k) for k in c))
    out.append("*NSET, NSET=LEFT")
    out.extend(str(mesh.nid(0, j)) for j in range(mesh.nj))
    return out


def write_deck(path, mesh, h, px, pz, E, nu, stresses=False, material="iso", e3_factor=1.0):
    """stresses: also write the expanded (3D) nodal stresses (--resultants);
    material, e3_factor: common.material_lines (iso: the committed references)."""
    out = []
    out.append("** flat_shell_ccx.py: clamped square plate, edge line load, S8R")
    out.append(f"** L={mesh.L} W={mesh.W} h={h} E={E} nu={nu} px={px} pz={pz} "
               f"nel={mesh.nx}x{mesh.ny}")
    out.extend(plate_mesh_lines(mesh))
    out.append("*NSET, NSET=RIGHT")
    out.extend(str(mesh.nid(mesh.ni - 1, j)) for j in range(mesh.nj))
    out.append("*MATERIAL, NAME=MAT")
    out.extend(material_lines(E, nu, material, e3_factor))
    out.append("*SHELL SECTION, ELSET=EALL, MATERIAL=MAT")
    out.append(f"{h:.15g}")
    out.append("*STEP")
    out.append("*STATIC")
    # Clamp.  ccx expands each shell node into 3 nodes through the thickness (no
    # "knot" is created here: the normals are unique and no moment is applied).
    #  - A translational SPC (DOF 1-3) on a shell node becomes an MPC on the
    #    expanded nodes that fixes only their MEAN (mid-surface) displacement, so
    #    DOF 1-3 alone is a hinge: with only the x=0 edge supported the structure is
    #    a mechanism (verified: ccx returns ~1e10 m displacements).
    #  - A rotational SPC (DOF 4-6) on a shell node without knot becomes a "mean
    #    rotation MPC" of the expanded nodes about the global axis (ccx manual,
    #    "Applying the SPC's to the expanded structure").  DOF 4 and 5 thus fix the
    #    through-thickness fibre (ux_top = ux_bot = 0, uy_top = uy_bot = 0).  DOF 6
    #    (drilling, axis along the fibre itself) is degenerate and has no effect:
    #    the results with "1, 5" and "1, 6" are bit-identical.
    #  The fibre can still change its length (uz_top = -uz_bot != 0, ~1e-5 m at
    #  h = 0.1), i.e. this is a Mindlin-type clamp, not a rigid wall.  But the
    #  middle node and the mean of top/bottom are both held, so the quadratic
    #  thickness stretch that plane stress needs with nu != 0 is suppressed at
    #  the clamp: the first element row is Poisson-locked, an O(element size)
    #  stiffening -> hence the geometric grading towards x = 0 (README).
    out.append("*BOUNDARY")
    out.append("LEFT, 1, 6, 0.0")
    out.append("*CLOAD")
    w = edge_load_weights(mesh.yc)
    for j in range(mesh.nj):
        n = mesh.nid(mesh.ni - 1, j)
        if px != 0.0:
            out.append(f"{n}, 1, {px * w[j]:.15g}")
        if pz != 0.0:
            out.append(f"{n}, 3, {pz * w[j]:.15g}")
    # Binary frd: values stored as float32 (~7 significant digits).  The ASCII
    # *NODE FILE output has only 6 (E12.5) and *NODE PRINT cannot address the
    # expanded nodes (they do not exist when sets are read).
    out.append("*NODE OUTPUT, OUTPUT=3D")
    out.append("U")
    if stresses:
        # Stresses of the expanded C3D20R bricks, extrapolated by ccx from the
        # integration points to the nodes and averaged over the elements sharing a
        # node (frd block STRESS: SXX SYY SZZ SXY SYZ SZX, global axes, binary).
        out.append("*ELEMENT OUTPUT, OUTPUT=3D")
        out.append("S")
    # reaction forces at the original clamped shell nodes (equilibrium check)
    out.append("*NODE PRINT, NSET=LEFT, TOTALS=ONLY")
    out.append("RF")
    out.append("*END STEP")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


# --------------------------------------------------------------------------- post
def corner_fibres(mesh, h, coords):
    """Expanded node numbers (bottom, middle, top) of the fibre at every element
    corner, ids[b, a] for the corner (xc[a], yc[b]), identified by coordinates
    (see extract_fields); also whether ccx's numbering is the documented one."""
    nx, ny = mesh.nx, mesh.ny
    tol = 1e-6 * min(np.diff(mesh.xl).min(), np.diff(mesh.yl).min(), h)

    def lattice_index(v, grid):
        k = int(np.searchsorted(grid, v))
        k = min(max(k, 0), len(grid) - 1)
        if k > 0 and abs(grid[k - 1] - v) < abs(grid[k] - v):
            k -= 1
        if abs(grid[k] - v) > tol:
            raise RuntimeError(f"coordinate {v} off lattice")
        return k

    # bucket expanded nodes by lattice position (x, y)
    fibre = {}
    for nid, (x, y, z) in coords.items():
        fibre.setdefault((lattice_index(x, mesh.xl), lattice_index(y, mesh.yl)),
                         []).append((z, nid))

    ids = np.zeros((ny + 1, nx + 1, 3), dtype=np.int64)  # [b, a] = (y index, x index)
    mapping_ok = True
    nk = mesh.ni * mesh.nj
    rank = {n: r for r, (n, _, _) in enumerate(mesh.nodes())}
    for b in range(ny + 1):
        for a in range(nx + 1):
            i, j = 2 * a, 2 * b
            f = sorted(fibre[(i, j)])
            if len(f) != 3:
                raise RuntimeError(f"expected 3 expanded nodes at corner {(a, b)}")
            (zb, nb), (zm, nm), (zt, nt) = f
            if not (abs(zb + h / 2) < tol and abs(zm) < tol and abs(zt - h / 2) < tol):
                raise RuntimeError(f"unexpected fibre z at {(a, b)}: {zb}, {zm}, {zt}")
            r = rank[mesh.nid(i, j)]
            if (nb, nm, nt) != (nk + 3 * r + 1, nk + 3 * r + 2, nk + 3 * r + 3):
                mapping_ok = False
            ids[b, a] = (nb, nm, nt)
    return ids, mapping_ok


def extract_fields(mesh, h, coords, disp):
    """Shell kinematics at the element-corner nodes from the expanded 3D nodes.

    At every corner shell node ccx creates three nodes on the fibre through the
    thickness (normal +z): bottom (z = -h/2), middle (z = 0) and top (z = +h/2);
    they are identified here by their coordinates.  Observed ccx 2.20 numbering
    (checked, not relied upon): the r-th defined shell node (r = 0, 1, ... in
    increasing node-number order) gets nk + 3r + 1, 2, 3 = bottom, middle, top,
    nk = highest input node number.  At mid-side shell nodes the middle node is
    generated but unused (C3D20R has only 2 nodes through the thickness there) and
    is absent from the .frd.

      mid-surface u = displacement of the middle node,
      ry = (ux_top - ux_bot)/h,   rx = -(uy_top - uy_bot)/h,
    which is the convention u(z) = u + z (r x n), n = +z:
      ux(z) = ux + z ry,  uy(z) = uy - z rx.
    Kirchhoff limit: ux(z) = ux - z dw/dx  ->  ry = -dw/dx (> 0 when w decreases
    with x, i.e. for the downward-bent cantilever), rx = +dw/dy.
      rz = 1/2 (d uy/dx - d ux/dy) of the mid-surface field (see drilling_rotation;
    `solve` recomputes it on the regular output grid).
    """
    ids, mapping_ok = corner_fibres(mesh, h, coords)
    U = np.array([[disp[n] for n in row] for row in ids[..., 1]], float)
    Ut = np.array([[disp[n] for n in row] for row in ids[..., 2]], float)
    Ub = np.array([[disp[n] for n in row] for row in ids[..., 0]], float)

    ry = (Ut[..., 0] - Ub[..., 0]) / h
    rx = -(Ut[..., 1] - Ub[..., 1]) / h
    rz = drilling_rotation(U, mesh.xc, mesh.yc)
    diag = {
        "expanded-node numbering as documented": mapping_ok,
        # mid node vs mean of top/bottom: through-thickness non-linearity of the
        # displacement, over ALL FE corner nodes (includes the clamp slivers)
        "FE mesh: max|u_mid-(u_top+u_bot)/2| (x,y,z)": np.abs(U - 0.5 * (Ut + Ub)).max(axis=(0, 1)),
    }
    return U, rx, ry, rz, diag, Ut, Ub


RESULTANT_NAMES = ["N11", "N22", "N12", "M11", "M22", "M12", "Q1", "Q2"]


def extract_resultants(mesh, h, coords, stress):
    """Shell stress resultants at the element corners from the expanded nodal stresses.

    ccx computes the C3D20R stresses at the 2 x 2 x 2 integration points, extrapolates
    them to the nodes and averages them over the elements sharing a node.  At each
    corner fibre (bottom z = -h/2, middle 0, top +h/2, see corner_fibres) with the
    stresses s_b, s_m, s_t (global = local axes: 1 = x, 2 = y, normal +z):
      N_ab = int s_ab dz           = h/6 (s_b + 4 s_m + s_t)          (Simpson)
      M_ab = int s_ab z dz         = h/6 (-h/2 s_b + h/2 s_t) = h^2/12 (s_t - s_b)
      Q_a  = int s_a3 dz           = h/6 (s_b + 4 s_m + s_t)   (s_13 = SZX, s_23 = SYZ)
    Simpson's rule is exact for any quadratic s(z) (z s(z) is then cubic), so these
    are the exact integrals of the quadratic through the three nodal values.  The
    extrapolation from 2 points through the thickness is linear in z at the corners
    (checked: max|s_m - (s_b + s_t)/2| is printed as a diagnostic), so N = h s_m.
    Returns R[b, a, k] in RESULTANT_NAMES order and a diagnostics dict.
    """
    ids, _ = corner_fibres(mesh, h, coords)
    S = {}
    for k, lvl in enumerate("bmt"):
        S[lvl] = np.array([[stress[n] for n in row] for row in ids[..., k]], float)
    # frd STRESS components: 0 SXX, 1 SYY, 2 SZZ, 3 SXY, 4 SYZ, 5 SZX
    simpson = h / 6.0 * (S["b"] + 4.0 * S["m"] + S["t"])
    moment = h * h / 12.0 * (S["t"] - S["b"])
    R = np.stack([simpson[..., 0], simpson[..., 1], simpson[..., 3],
                  moment[..., 0], moment[..., 1], moment[..., 3],
                  simpson[..., 5], simpson[..., 4]], axis=-1)
    Sa = np.stack([S["b"], S["m"], S["t"]])  # [level, b, a, component]
    lin = np.abs(S["m"] - 0.5 * (S["b"] + S["t"])).max(axis=(0, 1))
    diag = {"stress: max|s_mid-(s_top+s_bot)/2| / max|s| (xx,yy,zz,xy,yz,zx)":
            lin / np.maximum(np.abs(Sa).max(axis=(0, 1, 2)), 1e-300)}
    # thickness stress relative to the bending stress, at all corners and at those at
    # least 0.05 from every edge (the clamp, the loaded edge and the free corners
    # carry local 3-D stress states)
    X, Y = np.meshgrid(mesh.xc, mesh.yc)
    far = (np.minimum(np.minimum(X, mesh.L - X), np.minimum(Y, mesh.W - Y)) >= 0.05 - 1e-12)
    for lab, m in (("all corners", np.ones_like(far)), ("corners >= 0.05 from the edges", far)):
        diag[f"stress: max|szz| / max|sxx|, {lab}"] = \
            np.abs(Sa[:, m, 2]).max() / np.abs(Sa[:, m, 0]).max()
    return R, diag


def drilling_rotation(U, xc, yc):
    """rz = 1/2 (d uy/dx - d ux/dy) of the mid-surface field on a tensor grid
    (U[b, a] at x = xc[a], y = yc[b]); second-order finite differences, central
    inside, one-sided at the edges."""
    duy_dx = np.gradient(U[..., 1], xc, axis=1, edge_order=2)
    dux_dy = np.gradient(U[..., 0], yc, axis=0, edge_order=2)
    return 0.5 * (duy_dx - dux_dy)


def write_csv(path, res):
    """Regular grid x = a/nel, y = b/nel, rows sorted by y then x."""
    n = res["nel"]
    U, rx, ry, rz = res["U"], res["rx"], res["ry"], res["rz"]
    write_table(path, ["x", "y", "ux", "uy", "uz", "rx", "ry", "rz"],
                (((a / n, b / n), (U[b, a, 0], U[b, a, 1], U[b, a, 2], rx[b, a], ry[b, a], rz[b, a]))
                 for b in range(n + 1) for a in range(n + 1)))


def write_resultants_csv(path, res):
    """Resultants on the regular grid x = a/nel, y = b/nel, rows sorted by y then x."""
    n = res["nel"]
    R = res["R"]
    write_table(path, ["x", "y"] + RESULTANT_NAMES,
                (((a / n, b / n), R[b, a]) for b in range(n + 1) for a in range(n + 1)))


# --------------------------------------------------------------------------- driver
def solve(h, px, pz, nel, workdir, E=E_DEFAULT, nu=NU_DEFAULT, ccx="ccx",
          refine=1, grade=GRADE_DEFAULT, grade_corners=0, ratio=0.5, resultants=False,
          material="iso", e3_factor=1.0):
    """nel: output (CSV) grid; refine: FE elements per output interval;
    grade: geometric refinement levels towards the clamped edge x = 0;
    grade_corners: the same towards y = 0 and y = W (all along x);
    resultants: also the stress resultants (res["R"], see extract_resultants)."""
    xc = graded_axis(nel * refine, 1.0, grade, 0, ratio)
    yc = graded_axis(nel * refine, 1.0, grade_corners, grade_corners, ratio)
    mesh = Mesh(xc, yc)
    job = "flat_shell"
    write_deck(os.path.join(workdir, job + ".inp"), mesh, h, px, pz, E, nu, resultants,
               material, e3_factor)
    dt = run_ccx(workdir, job, ccx)
    coords, blocks = read_frd_blocks(os.path.join(workdir, job + ".frd"))
    U, rx, ry, rz, diag, Ut, Ub = extract_fields(mesh, h, coords, blocks["DISP"])
    rf = read_rf_totals(os.path.join(workdir, job + ".dat"))
    # indices of the regular output grid k/nel among the FE corner lines
    gx = [int(np.argmin(np.abs(xc - k / nel))) for k in range(nel + 1)]
    gy = [int(np.argmin(np.abs(yc - k / nel))) for k in range(nel + 1)]
    assert np.allclose(xc[gx], np.arange(nel + 1) / nel, atol=1e-12)
    assert np.allclose(yc[gy], np.arange(nel + 1) / nel, atol=1e-12)
    sub = np.ix_(gy, gx)
    # rz from the output grid, not from the graded FE grid: the slivers next to
    # the clamp carry a small spurious (hourglass-like) in-plane oscillation that
    # one-sided differences over 1e-5 m would amplify.
    g = np.arange(nel + 1) / nel
    rz_out = drilling_rotation(U[sub], g, g)
    diag["output grid: max|u_mid-(u_top+u_bot)/2| (x,y,z)"] = \
        np.abs(U[sub] - 0.5 * (Ut[sub] + Ub[sub])).max(axis=(0, 1))
    diag["output grid: max|uz_top-uz_bot| (thickness change)"] = \
        np.abs(Ut[sub][..., 2] - Ub[sub][..., 2]).max()
    out = dict(mesh=mesh, nel=nel, U=U[sub], rx=rx[sub], ry=ry[sub], rz=rz_out,
               diag=diag, rf=rf, time=dt, nx_fe=mesh.nx, ny_fe=mesh.ny)
    if resultants:
        R, rdiag = extract_resultants(mesh, h, coords, blocks["STRESS"])
        out["R"] = R[sub]
        out["R_fe"] = R  # on the whole (graded) FE corner grid
        diag.update(rdiag)
    return out


def tip(res):
    """Values at x = L, y = W/2 (nel even) or the mean of the two nearest nodes."""
    n = res["nel"]
    U, ry = res["U"], res["ry"]
    if n % 2 == 0:
        return U[n // 2, -1], ry[n // 2, -1]
    b0, b1 = n // 2, n // 2 + 1
    return 0.5 * (U[b0, -1] + U[b1, -1]), 0.5 * (ry[b0, -1] + ry[b1, -1])


def beam_theory(h, px, pz, E, nu, L=1.0):
    Ep = E / (1 - nu ** 2)
    I = h ** 3 / 12.0
    G = E / (2 * (1 + nu))
    ks = 5.0 / 6.0
    r = {}
    for tag, Em in (("plate E'", Ep), ("beam E", E)):
        r[tag] = dict(uz=pz * L ** 3 / (3 * Em * I) + pz * L / (ks * G * h),
                      uz_bend=pz * L ** 3 / (3 * Em * I),
                      ux=px * L / (Em * h),
                      ry=-pz * L ** 2 / (2 * Em * I))
    return r


def report(res, h, px, pz, E, nu):
    (ux, uy, uz), ry = tip(res)
    n = res["nel"]
    print(f"output grid nel={n}, FE mesh {res['nx_fe']}x{res['ny_fe']} S8R, "
          f"ccx time {res['time']:.1f} s")
    print(f"tip (x=1, y=0.5): ux = {ux:.7e}  uz = {uz:.7e}  ry = {ry:.7e}")
    bt = beam_theory(h, px, pz, E, nu, 1.0)
    for tag, r in bt.items():
        print(f"  Timoshenko strip ({tag}): uz = {r['uz']:.6e} (bending {r['uz_bend']:.6e})"
              f"  ux = {r['ux']:.6e}  ry = {r['ry']:.6e}")
        print(f"     ratio FEA/beam: uz {uz / r['uz'] if r['uz'] else float('nan'):.4f}"
              f"  ux {ux / r['ux'] if r['ux'] else float('nan'):.4f}"
              f"  ry {ry / r['ry'] if r['ry'] else float('nan'):.4f}")
    # sign / convention checks on the output grid
    U = res["U"]
    g = np.arange(n + 1) / n
    dwdx = np.gradient(U[..., 2], g, axis=1, edge_order=2)
    dwdy = np.gradient(U[..., 2], g, axis=0, edge_order=2)
    b, q, k = n // 2, n // 4, n // 2
    print(f"  check ry = -dw/dx (Kirchhoff, + shear) at tip: ry = {res['ry'][b, -1]:.6e}, "
          f"-dw/dx = {-dwdx[b, -1]:.6e}")
    print(f"  check ry = -dw/dx at x=0.5,y=0.5: ry = {res['ry'][b, k]:.6e}, "
          f"-dw/dx = {-dwdx[b, k]:.6e}")
    print(f"  check rx = +dw/dy at x=1, y=0.25: rx = {res['rx'][q, -1]:.6e}, "
          f"dw/dy = {dwdy[q, -1]:.6e}")
    asym = np.abs(U[..., 1] + U[::-1, :, 1]).max()
    print(f"  symmetry: max|uy(y)+uy(W-y)| = {asym:.3e} (max|uy| = {np.abs(U[..., 1]).max():.3e})")
    if res["rf"] is not None:
        print(f"  reaction total at x=0: {res['rf']}  (applied: "
              f"{px:.6e}, 0, {pz:.6e})")
    for k_, v in res["diag"].items():
        print(f"  {k_}: {v}")


def section_statics(res, h, px, pz, L=1.0, W=1.0, xs=(0.0, 0.25, 0.5, 0.75, 1.0)):
    """Statics of the cut x = const (the sides y = 0, W are free, the load is uniform
    along x = L): int N11 dy = px W, int N12 dy = 0, int Q1 dy = pz W and
    int M11 dy = -pz W (L - x) (M = int s z dz; pz < 0 bends the plate down, top in
    tension, M11 > 0).  Trapezoidal rule over the FE corner lines in y.
    Returns rows (x, [(name, FEA, exact)])."""
    mesh, R = res["mesh"], res["R_fe"]
    rows = []
    for x in xs:
        a = int(np.argmin(np.abs(mesh.xc - x)))
        col = R[:, a, :]
        integ = lambda k: np.trapz(col[:, k], mesh.yc)
        rows.append((mesh.xc[a], [("N11", integ(0), px * W), ("N12", integ(2), 0.0),
                                  ("M11", integ(3), -pz * W * (L - mesh.xc[a])),
                                  ("Q1", integ(6), pz * W)]))
    return rows


def report_resultants(res, h, px, pz):
    print("resultants (x = L/2, y = W/2 and x = 1/4, y = W/2):")
    n = res["nel"]
    for a in (n // 2, n // 4):
        v = res["R"][n // 2, a]
        print(f"  x={a / n:.4g}: " + "  ".join(f"{k}={x:.6e}" for k, x in zip(RESULTANT_NAMES, v)))
    print("  statics of the cuts x = const (FEA integral over y / exact):")
    for x, items in section_statics(res, h, px, pz):
        print(f"    x={x:.4g}: " + "  ".join(
            f"{k} {f:.6e}/{e:.6e}" for k, f, e in items))


def strip_check(a, base):
    """Closed-form check of the resultants' signs and factors: the same plate with
    nu = 0 (no anticlastic bending, no lateral contraction) is a Timoshenko
    cantilever of unit width, so pointwise N11 = px, M11 = -pz (L - x), Q1 = pz and
    N22 = N12 = M22 = M12 = Q2 = 0.  Prints the largest deviations, relative to
    |px|, |pz| L and |pz|, over x in [0.1, 0.9] and over all nodes."""
    wd = os.path.join(base, "strip_nu0")
    os.makedirs(wd, exist_ok=True)
    res = solve(a.h, a.px, a.pz, a.nel, wd, a.E, 0.0, a.ccx, a.refine, a.grade,
                a.grade_corners, a.ratio, resultants=True)
    n = res["nel"]
    x = np.arange(n + 1) / n
    X = np.broadcast_to(x[None, :], (n + 1, n + 1))
    exact = {"N11": a.px, "N22": 0.0, "N12": 0.0, "M11": -a.pz * (1.0 - X), "M22": 0.0,
             "M12": 0.0, "Q1": a.pz, "Q2": 0.0}
    scale = {"N": abs(a.px), "M": abs(a.pz), "Q": abs(a.pz)}
    inner = (X >= 0.1 - 1e-12) & (X <= 0.9 + 1e-12)
    print(f"nu = 0 strip check (h={a.h}, px={a.px}, pz={a.pz}, nel={n}, refine={a.refine}): "
          "max|FEA - exact| / scale (N: |px|, M: |pz| L, Q: |pz|), x in [0.1, 0.9] | all nodes")
    for k, name in enumerate(RESULTANT_NAMES):
        d = np.abs(res["R"][..., k] - exact[name]) / scale[name[0]]
        print(f"  {name}: {d[inner].max():.3e} | {d.max():.3e}")
    report_resultants(res, a.h, a.px, a.pz)


def convergence(a, base):
    """Mesh study: tip values per nel and field differences against the last
    (finest) entry on the grid of the first (coarsest) entry (nel multiples)."""
    rows, fields, rfields = [], [], []
    nels = [int(v) for v in a.convergence.split(",")]
    for nel in nels:
        wd = os.path.join(base, f"nel{nel}")
        os.makedirs(wd, exist_ok=True)
        res = solve(a.h, a.px, a.pz, nel, wd, a.E, a.nu, a.ccx,
                    a.refine, a.grade, a.grade_corners, a.ratio, a.resultants,
                    a.material, a.e3_factor)
        if a.resultants:
            rfields.append(res["R"])
        (ux, uy, uz), ry = tip(res)
        rows.append((nel, ux, uz, ry, res["time"], res["nx_fe"], res["ny_fe"]))
        print(f"nel={nel:4d} (FE {res['nx_fe']}x{res['ny_fe']})  ux_tip={ux:.7e}  "
              f"uz_tip={uz:.7e}  ry_tip={ry:.7e}  ({res['time']:.1f} s)", flush=True)
        fields.append(np.concatenate([res["U"], res["rx"][..., None], res["ry"][..., None],
                                      res["rz"][..., None]], axis=-1))
    ref = rows[-1]
    print(f"\ngrade={a.grade} grade_corners={a.grade_corners} refine={a.refine}; "
          f"relative to nel={ref[0]}:")
    print("| nel | FE mesh | ux_tip | uz_tip | ry_tip | d ux_tip | d uz_tip | d ry_tip |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[5]}x{r[6]} | {r[1]:.7e} | {r[2]:.7e} | {r[3]:.7e} | "
              f"{(r[1] / ref[1] - 1) * 100:+.4f}% | {(r[2] / ref[2] - 1) * 100:+.4f}% | "
              f"{(r[3] / ref[3] - 1) * 100:+.4f}% |")
    n0 = nels[0]
    if all(n % n0 == 0 for n in nels):
        print(f"\nfield differences vs nel={ref[0]} on the {n0}x{n0} grid, "
              "max|diff| / max|ref| per column:")
        names = ["ux", "uy", "uz", "rx", "ry", "rz"]
        fr = fields[-1][::nels[-1] // n0, ::nels[-1] // n0]
        print("| nel | " + " | ".join(names) + " |")
        print("|---" * (len(names) + 1) + "|")
        for nel, f in zip(nels[:-1], fields[:-1]):
            fc = f[::nel // n0, ::nel // n0]
            d = [np.abs(fc[..., k] - fr[..., k]).max() / np.abs(fr[..., k]).max()
                 for k in range(6)]
            print(f"| {nel} | " + " | ".join(f"{v:.2e}" for v in d) + " |")
        print("\nthe same, excluding the strip x < 0.1 next to the clamp (clamped-corner "
              "singularities):")
        keep = np.arange(n0 + 1) / n0 >= 0.1 - 1e-12
        print("| nel | " + " | ".join(names) + " |")
        print("|---" * (len(names) + 1) + "|")
        for nel, f in zip(nels[:-1], fields[:-1]):
            fc = f[::nel // n0, ::nel // n0]
            d = [np.abs(fc[:, keep, k] - fr[:, keep, k]).max() / np.abs(fr[..., k]).max()
                 for k in range(6)]
            print(f"| {nel} | " + " | ".join(f"{v:.2e}" for v in d) + " |")
    if rfields and all(n % n0 == 0 for n in nels):
        # relative L2 differences of the resultants against the finest entry on the
        # coarsest grid; 'interior': at least 2 delta = 2 * 3.015 / 150 from every edge
        # (the mask of tools/verify_resultants.py)
        g = np.arange(n0 + 1) / n0
        G = np.minimum(np.minimum(g[None, :], 1 - g[None, :]), np.minimum(g[:, None], 1 - g[:, None]))
        inner = G >= 2 * 3.015 / 150 - 1e-12
        fr = rfields[-1][::nels[-1] // n0, ::nels[-1] // n0]
        for lab, m in (("all nodes", np.ones_like(inner)), ("interior (>= 0.0402 from the edges)", inner)):
            print(f"\nresultants: relative L2 difference vs nel={ref[0]} on the {n0}x{n0} grid, {lab}:")
            print("| nel | " + " | ".join(RESULTANT_NAMES) + " |")
            print("|---" * (len(RESULTANT_NAMES) + 1) + "|")
            for nel, f in zip(nels[:-1], rfields[:-1]):
                fc = f[::nel // n0, ::nel // n0]
                d = [np.linalg.norm((fc[..., k] - fr[..., k])[m]) / np.linalg.norm(fr[..., k][m])
                     for k in range(len(RESULTANT_NAMES))]
                print(f"| {nel} | " + " | ".join(f"{v:.2e}" for v in d) + " |")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--h", type=float, default=0.1, help="thickness [m] (0.1)")
    p.add_argument("--px", type=float, default=1e7, help="edge load in +x [N/m] (1e7)")
    p.add_argument("--pz", type=float, default=-1e7, help="edge load in z [N/m] (-1e7)")
    p.add_argument("--nel", type=int, default=60, help="elements per side (60)")
    p.add_argument("--E", type=float, default=E_DEFAULT, help="Young's modulus (200e9)")
    p.add_argument("--nu", type=float, default=NU_DEFAULT, help="Poisson ratio (0.45)")
    p.add_argument("--out", help="CSV to write (x,y,ux,uy,uz,rx,ry,rz on corner grid)")
    common.add_work_args(p)
    p.add_argument("--refine", type=int, default=1,
                   help="FE elements per output-grid interval (1)")
    p.add_argument("--grade", type=int, default=GRADE_DEFAULT,
                   help="geometric refinement levels of the FE mesh towards the "
                   "clamped edge x=0 (%d); 0 = uniform mesh" % GRADE_DEFAULT)
    p.add_argument("--grade-corners", type=int, default=0,
                   help="geometric refinement levels towards y=0 and y=W (0)")
    p.add_argument("--ratio", type=float, default=0.5, help="grading ratio (0.5)")
    p.add_argument("--material", choices=("iso", "ps"), default="iso",
                   help="iso (isotropic, the L10/L100 references) or ps (plane stress about "
                   "the normal, nu13 = nu23 = 0; the L1000 reference)")
    p.add_argument("--e3-factor", type=float, default=1.0,
                   help="ps only: thickness modulus E3 = factor * E (1; the L1000 reference "
                   "uses 1e-3 against the solver's round-off, README)")
    p.add_argument("--resultants", help="also write the stress resultants N11 N22 N12 "
                   "M11 M22 M12 Q1 Q2 on the same corner grid to this CSV (through-thickness "
                   "integrals of the expanded nodal stresses, see extract_resultants); with "
                   "--convergence: compare the resultant fields too (any value)")
    p.add_argument("--strip-check", action="store_true",
                   help="closed-form check of the resultants: the same deck with nu = 0 "
                   "(pointwise beam statics), no CSV")
    p.add_argument("--convergence", help="comma-separated nel list: run a mesh study "
                   "(tip values only, no CSV)")
    a = p.parse_args(argv)

    with common.work_dir(a, "flat_shell_ccx_") as base:
        if a.strip_check:
            strip_check(a, base)
            return 0
        if a.convergence:
            convergence(a, base)
            return 0
        res = solve(a.h, a.px, a.pz, a.nel, base, a.E, a.nu, a.ccx,
                    a.refine, a.grade, a.grade_corners, a.ratio, bool(a.resultants),
                    a.material, a.e3_factor)
        report(res, a.h, a.px, a.pz, a.E, a.nu)
        if a.resultants:
            report_resultants(res, a.h, a.px, a.pz)
        if a.out:
            write_csv(a.out, res)
            print(f"wrote {a.out}")
        if a.resultants:
            write_resultants_csv(a.resultants, res)
            print(f"wrote {a.resultants}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
