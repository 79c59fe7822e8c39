#!/usr/bin/python3
"""Shared pieces of the CalculiX (ccx) reference scripts in tools/fea.

Imported by flat_shell_ccx.py, curved_panel_ccx.py, t_bracket_ccx.py (and, through
them, the solid scripts), heated_plate_ccx.py and stiffened_panel_ccx.py:

  * graded_axis       regular corner lines plus geometric refinement at either end;
  * material_lines    the *ELASTIC card: isotropic, or the plane-stress material ("ps",
                      nu13 = nu23 = 0 about the shell normal; optionally a softer E3);
  * edge_load_weights consistent nodal weights of a uniform line load on quadratic edges;
  * run_ccx           run ccx on JOB.inp in a work directory (all cores unless the
                      OMP_NUM_THREADS / CCX_NPROC_* variables say otherwise);
  * read_frd_blocks   binary .frd: node coordinates and every nodal result block
    (read_frd_binary: coordinates and DISP only), read_frd_elements: element
    connectivity (the expanded bricks of a shell model, GraphiX node order);
  * read_rf_totals    the first total of a *NODE PRINT, TOTALS=ONLY block of the .dat;
  * write_table       a CSV with coordinate columns printed %.10g and value columns
                      %.9e (the format of every reference in tests/reference);
  * add_work_args, work_dir  the scripts' --workdir/--keep/--ccx options and the work
                      directory they name (a temporary one, deleted unless --keep).

The functions are the ones the scripts used to define (or import from flat_shell_ccx.py)
before, moved here unchanged; the committed references regenerate identically
(tools/fea/README.md, "Shared code").  Not a command-line tool: --help says so.
"""

import contextlib
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time

import numpy as np


# --------------------------------------------------------------------------- mesh
def graded_axis(nel, length, lo_levels=0, hi_levels=0, ratio=0.5):
    """Corner coordinates: the regular grid k*length/nel, k = 0..nel, plus a
    geometric refinement at either end: the end interval of the regular grid is
    split at length/nel * ratio**m, m = 1..levels (smallest element at the end).
    The regular grid points are always corner lines (they are the CSV grid)."""
    d = length / nel
    pts = set(np.round(np.arange(nel + 1) * d, 15))
    for m in range(1, lo_levels + 1):
        pts.add(round(d * ratio ** m, 15))
    for m in range(1, hi_levels + 1):
        pts.add(round(length - d * ratio ** m, 15))
    return np.array(sorted(pts))


def edge_load_weights(yc):
    """Consistent nodal weights (x line-load intensity) along the quadratic edge x = L.

    Each 3-node edge of length le with a uniform load q has nodal forces
    q*le*(1/6, 4/6, 1/6).  Interior corner nodes collect 1/6 from each of their two
    edges, the end nodes (y = 0 and y = W) belong to one edge only.
    Returns the weights for lattice rows j = 0 .. 2*ny; they sum to W.
    """
    le = np.diff(yc)
    w = np.zeros(2 * len(le) + 1)
    w[1::2] = 4.0 / 6.0 * le
    w[0:-1:2] += le / 6.0
    w[2::2] += le / 6.0
    return w


# --------------------------------------------------------------------------- material
def material_lines(E, nu, material="iso", e3_factor=1.0):
    """*ELASTIC card.  iso: isotropic.  ps: engineering constants E1 = E2 = E, E3 =
    e3_factor * E, nu12 = nu, nu13 = nu23 = 0, G12 = G13 = G23 = G (the curved tool's
    plane-stress material).  For expanded shells ccx 2.20 reads
    orthotropic/anisotropic constants in a shell-local system whose axis 3 is
    the shell normal (checked: a plate tilted by +-15 deg about x gives results
    identical to the untilted one to all printed digits, and ORIENTATION= on a
    non-composite *SHELL SECTION has no effect), so this is the plane-stress
    material about the local normal everywhere on a curved shell.  With nu13 = nu23
    = 0 the thickness modulus E3 only sets the fibre stretch under sigma_zz (about 0
    in a shell); e3_factor < 1 lowers the stiffest (thickness) terms of the expanded
    bricks, which at L/h = 1000 otherwise cost the direct solver about 1e-3 of the
    solution in round-off (README, "L/h = 1000")."""
    if material == "iso":
        return ["*ELASTIC", f"{E:.15g}, {nu:.15g}"]
    if material != "ps":
        raise ValueError(f"material {material!r}: iso or ps")
    G = E / (2 * (1 + nu))
    E3 = E * e3_factor
    return ["*ELASTIC, TYPE=ENGINEERING CONSTANTS",
            f"{E:.15g}, {E:.15g}, {E3:.15g}, {nu:.15g}, 0.0, 0.0, {G:.15g}, {G:.15g}",
            f"{G:.15g}"]


# --------------------------------------------------------------------------- ccx
def run_ccx(workdir, job, ccx="ccx"):
    env = dict(os.environ)
    ncpu = str(os.cpu_count() or 1)
    env.setdefault("OMP_NUM_THREADS", ncpu)
    env.setdefault("CCX_NPROC_STIFFNESS", ncpu)
    env.setdefault("CCX_NPROC_EQUATION_SOLVER", ncpu)
    t0 = time.time()
    with open(os.path.join(workdir, job + ".log"), "w") as log:
        r = subprocess.run([ccx, "-i", job], cwd=workdir, stdout=log,
                           stderr=subprocess.STDOUT, env=env)
    dt = time.time() - t0
    logtxt = open(os.path.join(workdir, job + ".log")).read()
    if r.returncode != 0 or "*ERROR" in logtxt:
        sys.stderr.write(logtxt[-3000:])
        raise RuntimeError(f"ccx failed (rc={r.returncode}), see {workdir}/{job}.log")
    return dt


NNODE_PER_TYPE = {1: 8, 2: 6, 3: 4, 4: 20, 5: 15, 6: 10, 7: 3, 8: 6, 9: 4,
                  10: 8, 11: 2, 12: 3}


def read_frd_binary(path):
    """Coordinates and the DISP block of a binary .frd (see read_frd_blocks)."""
    coords, blocks = read_frd_blocks(path)
    return coords, blocks.get("DISP", {})


def read_frd_blocks(path):
    """Parse a binary .frd (from *NODE/*ELEMENT OUTPUT): coordinates and every
    nodal result block, {name: {nid: values}} (DISP: 3, STRESS: 6 components,
    FORC: 3).

    Layout (CalculiX GraphiX result format, binary flavour): text header lines;
    '    2C' block: n records (int32 id, 3 x float64 xyz); '    3C' block: n
    records (4 x int32 [id, type, group, mat] + nodes int32); result block: text
    lines '  100CL ...', '-4 ...', '-5 ...' then records (int32 id, ncomp x float32).
    """
    data = open(path, "rb").read()
    pos = 0
    coords, blocks = {}, {}

    def line_at(p):
        q = data.index(b"\n", p)
        return data[p:q].decode("latin-1"), q + 1

    while pos < len(data):
        line, nxt = line_at(pos)
        key = line.split()[0] if line.split() else ""
        if key == "9999":
            break
        if key == "2C":
            n = int(line[6:36])
            fmt = int(line[36:].split()[-1]) if line[36:].split() else 0
            if fmt < 2:
                raise RuntimeError("frd coordinates not binary")
            pos = nxt
            rec = struct.Struct("<i3d")
            for k in range(n):
                nid, x, y, z = rec.unpack_from(data, pos + k * rec.size)
                coords[nid] = (x, y, z)
            pos += n * rec.size
            continue
        if key == "3C":
            n = int(line[6:36])
            pos = nxt
            for _ in range(n):
                _, typ, _, _ = struct.unpack_from("<4i", data, pos)
                pos += 16 + 4 * NNODE_PER_TYPE[typ]
            continue
        if key == "100CL":
            f = line.split()
            nval = int(f[3])
            pos = nxt
            head, pos = line_at(pos)  # -4  NAME  ncomp  irtype
            name = head.split()[1]
            ncomp_listed = int(head.split()[2])
            comps = []
            for _ in range(ncomp_listed):
                l5, pos = line_at(pos)
                comps.append(l5.split()[1])
            nstore = len([c for c in comps if c != "ALL"])
            rec = struct.Struct("<i%df" % nstore)
            blk = blocks.setdefault(name, {})
            for k in range(nval):
                vals = rec.unpack_from(data, pos + k * rec.size)
                blk[vals[0]] = vals[1:]
            pos += nval * rec.size
            continue
        pos = nxt
    return coords, blocks


def read_frd_elements(path):
    """{element id: (type, [node ids])} from the binary '3C' block of a .frd (the
    expanded C3D20(R) bricks keep the shell element's number).  Node order of a
    20-node brick as the .frd lists it (GraphiX he20): bottom corners 1-4, top
    corners 5-8, bottom mid-edges 9-12, through-thickness mid-edges 13-16, top
    mid-edges 17-20 (bottom = the -normal side of the shell)."""
    data = open(path, "rb").read()
    p = data.index(b"    3C")
    q = data.index(b"\n", p)
    n = int(data[p:q].decode("latin-1")[6:36])
    pos, out = q + 1, {}
    for _ in range(n):
        eid, typ, _, _ = struct.unpack_from("<4i", data, pos)
        k = NNODE_PER_TYPE[typ]
        out[eid] = (typ, list(struct.unpack_from("<%di" % k, data, pos + 16)))
        pos += 16 + 4 * k
    return out


def read_rf_totals(path):
    """Total reaction force of the first TOTALS=ONLY set from the .dat file."""
    txt = open(path).read().splitlines()
    for k, l in enumerate(txt):
        if "total force" in l.lower() or "forces (fx,fy,fz)" in l.lower():
            for m in range(k + 1, min(k + 4, len(txt))):
                f = txt[m].split()
                if len(f) >= 3:
                    try:
                        return tuple(float(v) for v in f[-3:])
                    except ValueError:
                        pass
    return None


# --------------------------------------------------------------------------- CSV
def write_table(path, header, rows):
    """CSV: header (a list of column names), then per row (coords, values): the
    coordinates printed %.10g, the values %.9e (ccx's results are float32, about 7
    significant digits).  Creates the folder."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for coords, vals in rows:
            f.write(",".join(f"{c:.10g}" for c in coords) + "," +
                    ",".join(f"{v:.9e}" for v in vals) + "\n")


if __name__ == "__main__":
    import argparse
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    print("common.py is a module of tools/fea, imported by the ccx scripts; nothing to run.")


# --------------------------------------------------------------------------- work directory
def add_work_args(p):
    """The --workdir, --keep and --ccx options every script has."""
    p.add_argument("--workdir", help="ccx work directory (default: a temp dir, deleted)")
    p.add_argument("--keep", action="store_true", help="keep the work directory")
    p.add_argument("--ccx", default=shutil.which("ccx") or "/usr/bin/ccx")


@contextlib.contextmanager
def work_dir(a, prefix):
    """The work directory of the parsed options a: --workdir (created if missing, kept), or a
    temporary one (prefix) deleted at the end unless --keep (then its path is printed)."""
    if a.workdir:
        os.makedirs(a.workdir, exist_ok=True)
        base, made = os.path.abspath(a.workdir), False
    else:
        base, made = tempfile.mkdtemp(prefix=prefix), True
    try:
        yield base
    finally:
        if made and not a.keep:
            shutil.rmtree(base, ignore_errors=True)
        elif made:
            print(f"work directory kept: {base}")
