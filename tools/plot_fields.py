#!/usr/bin/python3
"""Colour maps of a shell's DOFs from a pdshell points.csv, one panel per part.

usage: plot_fields.py POINTS_CSV OUTDIR [--title T] [--banner TEXT] [--history HISTORY_CSV]
                      [--energy ENERGY_CSV]

Reads a CSV whose header includes x,y,z,ux,uy,uz,rx,ry,rz (more columns are ignored; damage and
part are optional) and writes ux.png ... rz.png and u_mag.png (|u|) into OUTDIR, plus damage.png
when damage is not all zero. Each part (column `part`; joint points are drawn with the part they
are listed in) gets its own panel in its own surface coordinates, found from the points alone:
a flat part in its plane (global axes where the plane contains them), a cylinder or a surface
of revolution unrolled (angle around the fitted axis × axial coordinate or meridian arc length),
a slightly curved part on its best-fit plane, anything else in a 3-D view.

Signed fields (ux ... rz) use a diverging map whose levels are symmetric about 0, with 0 at the
centre of the middle (neutral) bin, so that values near zero show no false step; unsigned ones
(|u|, damage) a perceptual map. --banner TEXT (the run's stop reason, from pdshell) is drawn in
red on every map; a map of a state with fully detached points (damage 1) says so. --history and
--energy also draw load_displacement.png and energy.png (tools/plot_history.py) in the same
process, which saves a Python start. With two free cores, the maps after the first are shared with
a forked copy of the process.
Exits 0 with a note on stderr when matplotlib is not installed, so a batch run that only wants
the numbers does not fail; exits 2 on bad input.
"""

import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # plot_history, beside it

DOFS = ["ux", "uy", "uz", "rx", "ry", "rz"]
UNITS = {"ux": "m", "uy": "m", "uz": "m", "rx": "rad", "ry": "rad", "rz": "rad", "damage": "-",
         "u_mag": "m"}
LABELS = {"ux": "displacement ux", "uy": "displacement uy", "uz": "displacement uz",
          "rx": "rotation rx", "ry": "rotation ry", "rz": "rotation rz",
          "u_mag": "displacement magnitude |u|", "damage": "damage φ"}
SIGNED_CMAP = "RdBu_r"
UNSIGNED_CMAP = "viridis"
DAMAGE_CMAP = "inferno_r"
DPI = 110
# Parts with more points are drawn as a rectangle per point rather than filled contours.
CONTOUR_MAX_POINTS = 60000


class InputError(Exception):
    pass


def _read_csv_checked(path):
    """The careful reader: every line checked, errors name the file and line."""
    import numpy as np

    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            rows = [(i + 1, r) for i, r in enumerate(csv.reader(f))]
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    rows = [(n, r) for n, r in rows if r and any(c.strip() for c in r)
            and not r[0].lstrip().startswith("#")]
    if not rows:
        raise InputError(f"{path}: empty file: no header line")
    header = [c.strip() for c in rows[0][1]]
    if len(set(header)) != len(header):
        raise InputError(f"{path}:{rows[0][0]}: duplicate column names")
    data = np.empty((len(rows) - 1, len(header)))
    for k, (n, r) in enumerate(rows[1:]):
        if len(r) != len(header):
            raise InputError(f"{path}:{n}: {len(r)} fields, expected {len(header)}")
        try:
            data[k] = [float(c) for c in r]
        except ValueError as e:
            raise InputError(f"{path}:{n}: {e}")
    return {name: data[:, j] for j, name in enumerate(header)}


def read_csv(path):
    """Returns {column: numpy array}; raises InputError naming the file and line.

    A well-formed file (pdshell's own) is read by numpy in one go; anything numpy refuses is
    read again line by line, which names the bad line."""
    import numpy as np
    import warnings

    try:
        with open(path, encoding="utf-8-sig") as f:
            first = f.readline()
            header = [c.strip() for c in next(csv.reader([first]))] if first.strip() else []
            if not header or header[0].startswith("#") or len(set(header)) != len(header):
                raise ValueError
            with warnings.catch_warnings():
                warnings.simplefilter("error")  # an empty body: let the careful reader say so
                data = np.loadtxt(f, delimiter=",", comments="#", ndmin=2)
        if data.shape[0] == 0 or data.shape[1] != len(header):
            raise ValueError
    except (OSError, ValueError, UnicodeDecodeError, UserWarning, StopIteration):
        return _read_csv_checked(path)
    return {name: data[:, j] for j, name in enumerate(header)}


def in_plane_axes(cols):
    """The two coordinate names of largest extent, in x, y, z order."""
    import numpy as np

    extent = {}
    for a in ("x", "y", "z"):
        v = cols[a][np.isfinite(cols[a])]
        extent[a] = float(v.max() - v.min()) if v.size else 0.0
    two = sorted(sorted(extent, key=lambda a: -extent[a])[:2])
    return two[0], two[1]


# ---------------------------------------------------------------------------------------------
# Surface coordinates of one part.

AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def _vec_name(v):
    """A direction's name: 'x' for a global axis, else its components."""
    import numpy as np

    for name, e in AXES.items():
        if abs(float(np.dot(v, e))) > 1.0 - 1e-9:
            return name if np.dot(v, e) > 0 else "-" + name
    return "(" + ", ".join(f"{c + 0.0:.3g}" for c in np.round(v, 3)) + ")"


def _positive(v):
    """v with its largest component positive (a stable sign for a fitted direction)."""
    import numpy as np

    return v if v[int(np.argmax(np.abs(v)))] >= 0 else -v


class Param:
    """A part's 2-D coordinates (u, v) with axis labels; kind 'plane', 'revolution', 'pca' or
    '3d' (then xyz is drawn); aspect: display length of a v unit over a u unit."""

    def __init__(self, kind, u=None, v=None, labels=("", ""), aspect=1.0, note="", xyz=None):
        self.kind, self.u, self.v, self.labels = kind, u, v, labels
        self.aspect, self.note, self.xyz = aspect, note, xyz


def _plane_param(pts, centre, vt):
    import numpy as np

    n = vt[2]
    for k, name in enumerate("xyz"):  # normal along a global axis: the other two global axes
        if abs(n[k]) > 1.0 - 1e-6:
            a, b = [c for c in "xyz" if c != name]
            i, j = "xyz".index(a), "xyz".index(b)
            return Param("plane", pts[:, i], pts[:, j], (f"{a} [m]", f"{b} [m]"),
                         note=f"plane {a}{b}")
    for k, name in enumerate("xyz"):  # a global axis in the plane: it and the one across it
        if abs(n[k]) < 1e-6:
            e1 = np.array(AXES[name])
            e2 = _positive(np.cross(n, e1))
            v = (pts - centre) @ e2
            return Param("plane", pts[:, k], v - v.min(),
                         (f"{name} [m]", f"along {_vec_name(e2)} [m]"), note="plane")
    e1, e2 = _positive(vt[0]), _positive(vt[1])
    u, v = (pts - centre) @ e1, (pts - centre) @ e2
    return Param("plane", u - u.min(), v - v.min(),
                 (f"along {_vec_name(e1)} [m]", f"along {_vec_name(e2)} [m]"), note="plane")


def _frame(a):
    """Unit vectors (e1, e2) with (e1, e2, a) right-handed; for a global axis, the next two."""
    import numpy as np

    for k, name in enumerate("xyz"):
        if abs(a[k]) > 1.0 - 1e-12:
            e1 = np.array(AXES["xyz"[(k + 1) % 3]])
            return e1, np.cross(a, e1)
    e1 = np.cross(a, np.array(AXES["xyz"[int(np.argmin(np.abs(a)))]]))
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(a, e1)


def _revolution_fit(pts, a):
    """Fits a surface of revolution about direction a. Returns (residual, fit dict)."""
    import numpy as np

    e1, e2 = _frame(a)
    pu, pv, h = pts @ e1, pts @ e2, pts @ a
    n = len(h)
    # Centre: x² + y² + D x + E y + F(h) = 0, F constant per bin of h (eliminated by centring).
    nb = int(np.clip(n // 30, 4, 60))
    hspan = float(h.max() - h.min())
    hb = np.zeros(n, dtype=int) if hspan == 0 else \
        np.minimum(((h - h.min()) / hspan * nb).astype(int), nb - 1)
    w = pu * pu + pv * pv
    cnt = np.bincount(hb, minlength=nb).astype(float)
    cnt[cnt == 0] = 1.0

    def centred(q):
        return q - (np.bincount(hb, weights=q, minlength=nb) / cnt)[hb]

    A = np.stack([centred(pu), centred(pv)], axis=1)
    try:
        (D, E), *_ = np.linalg.lstsq(A, -centred(w), rcond=None)
    except np.linalg.LinAlgError:
        return np.inf, None
    cu, cv = -D / 2.0, -E / 2.0
    r = np.hypot(pu - cu, pv - cv)
    hc = 0.5 * (h.max() + h.min())
    # The profile (r, h) seen from the axis point at mid-height: its angle p orders it (a
    # star-shaped profile: a cylinder, a cone, a cup, an egg), its distance ρ is a function of p.
    p = np.arctan2(h - hc, r)
    rho = np.hypot(r, h - hc)
    npb = int(np.clip(n // 20, 8, 200))
    pspan = float(p.max() - p.min())
    pb = np.zeros(n, dtype=int) if pspan == 0 else \
        np.minimum(((p - p.min()) / pspan * npb).astype(int), npb - 1)
    c = np.bincount(pb, minlength=npb).astype(float)
    m = np.bincount(pb, weights=rho, minlength=npb) / np.maximum(c, 1.0)
    size = float(np.ptp(pts, axis=0).max())
    # Relative to the part's size (not to ρ: a nearly flat part fits any huge radius).
    resid = float(np.sqrt(np.mean((rho - m[pb]) ** 2)) / max(size, 1e-300))
    if not np.isfinite(resid) or r.mean() > 50.0 * size:  # an almost flat part: not this
        return np.inf, None
    return resid, dict(e1=e1, e2=e2, a=a, cu=cu, cv=cv, r=r, h=h, p=p, pb=pb, npb=npb, c=c)


def _revolution_param(fit, axis_name):
    import numpy as np

    r, h = fit["r"], fit["h"]
    theta = np.degrees(np.arctan2(fit["tv"], fit["tu"]))
    # Cut the circle at its largest empty gap, so that the part is one piece in θ.
    s = np.sort(np.mod(theta, 360.0))
    gaps = np.diff(np.concatenate([s, [s[0] + 360.0]]))
    k = int(np.argmax(gaps))
    real = gaps[gaps > 1e-6]  # between distinct angles (points of a ring share theirs)
    typical = float(np.median(real)) if real.size else 360.0
    if gaps[k] < 3.0 * typical:
        theta = np.mod(theta, 360.0)  # a closed ring: 0 ... 360°
    else:
        start = s[(k + 1) % len(s)]
        theta = start + np.mod(theta - start, 360.0)
        if 0.5 * (theta.min() + theta.max()) > 180.0:
            theta -= 360.0
    rmax = float(r.max())
    aspect = 180.0 / (np.pi * max(rmax, 1e-300))  # true length at the widest ring
    axis = axis_name.lstrip("-") if len(axis_name) <= 2 else "axis"
    if float(np.std(r)) < 0.02 * float(r.mean()):  # a cylinder: the axial coordinate
        return Param("revolution", theta, h, (f"θ about {axis_name} [deg]", f"{axis} [m]"),
                     aspect, note=f"cylinder R = {r.mean():.4g} m, axis {axis_name}")
    # A general surface of revolution: the arc length along the meridian, from the profile's
    # mean point per bin of p, in the order of p.
    npb, pb, c = fit["npb"], fit["pb"], fit["c"]
    keep = c > 0
    mr = (np.bincount(pb, weights=r, minlength=npb) / np.maximum(c, 1.0))[keep]
    mh = (np.bincount(pb, weights=h, minlength=npb) / np.maximum(c, 1.0))[keep]
    mp = (np.bincount(pb, weights=fit["p"], minlength=npb) / np.maximum(c, 1.0))[keep]
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(mr), np.diff(mh)))])
    s_pts = np.interp(fit["p"], mp, arc)
    # Start the arc length at the profile's end nearest the axis (a pole), if one is nearer.
    if mr[-1] < mr[0]:
        s_pts = arc[-1] - s_pts
    return Param("revolution", theta, s_pts - s_pts.min(),
                 (f"θ about {axis_name} [deg]", "meridian arc length [m]"), aspect,
                 note=f"revolution about {axis_name}")


def surface_param(pts):
    """The best 2-D parametrisation of a part's points (n × 3)."""
    import numpy as np

    centre = pts.mean(axis=0)
    ext = np.ptp(pts, axis=0)
    if len(pts) < 3 or np.sort(ext)[1] == 0.0:  # a point or a line: its two widest global axes
        i, j = sorted(np.argsort(-ext, kind="stable")[:2])
        return Param("plane", pts[:, i], pts[:, j], (f"{'xyz'[i]} [m]", f"{'xyz'[j]} [m]"))
    try:
        _, _, vt = np.linalg.svd(pts - centre, full_matrices=False)
    except np.linalg.LinAlgError:
        return Param("3d", xyz=pts, note="3-D view")
    ext = np.ptp((pts - centre) @ vt.T, axis=0)
    if ext[2] <= 1e-6 * ext[0]:
        return _plane_param(pts, centre, vt)
    best = (np.inf, None, "")
    cands = [(np.array(e), name) for name, e in AXES.items()]
    cands += [(_positive(vt[k]), _vec_name(_positive(vt[k]))) for k in range(3)]
    for a, name in cands:
        res, fit = _revolution_fit(pts, a)
        if res < best[0] - 1e-9:
            best = (res, fit, name)
    if best[0] < 0.005:
        fit = best[1]
        fit["tu"] = pts @ fit["e1"] - fit["cu"]
        fit["tv"] = pts @ fit["e2"] - fit["cv"]
        return _revolution_param(fit, best[2])
    if ext[2] <= 0.15 * ext[0]:  # slightly curved: its best-fit plane
        par = _plane_param(pts, centre, vt)
        par.kind, par.note = "pca", "projected on its best-fit plane"
        return par
    return Param("3d", xyz=pts, note="3-D view")


# ---------------------------------------------------------------------------------------------
# Drawing.

def triangulation(px, py):
    """Delaunay triangulation with long triangles masked, so holes and notches stay empty.

    Returns None when the points cannot be triangulated (fewer than 3, or all collinear)."""
    import numpy as np
    import matplotlib.tri as mtri

    if px.size < 3:
        return None
    try:
        tri = mtri.Triangulation(px, py)
    except (ValueError, RuntimeError):
        return None
    t = tri.triangles
    if t.size == 0:
        return None
    edges = np.stack([np.hypot(px[t[:, a]] - px[t[:, b]], py[t[:, a]] - py[t[:, b]])
                      for a, b in ((0, 1), (1, 2), (2, 0))], axis=1)
    longest = edges.max(axis=1)
    # A typical triangle's longest edge is ~ the point spacing (a grid cell's diagonal); one
    # that spans a hole, notch or concave boundary is much longer.
    mask = longest > 2.0 * np.median(longest)
    # Slivers along straight boundaries (collinear hull points) carry no area worth drawing.
    with np.errstate(invalid="ignore", divide="ignore"):
        mask |= mtri.TriAnalyzer(tri).get_flat_tri_mask(min_circle_ratio=0.01, rescale=False)
    if mask.all():
        return None
    tri.set_mask(mask)
    return tri


def save_atomic(fig, path, dpi=150):
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp")
    try:
        fig.savefig(tmp, format="png", dpi=dpi)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _nice(x):
    """The smallest 1, 2, 2.5 or 5 × 10^k at or above x > 0."""
    import math

    e = math.floor(math.log10(x))
    for m in (1.0, 2.0, 2.5, 5.0, 10.0):
        if m * 10.0 ** e >= x * (1 - 1e-12):
            return m * 10.0 ** e
    return 10.0 ** (e + 1)


def signed_levels(amax, half_bins=8):
    """Bin edges symmetric about 0 with 0 at the centre of the middle bin: edges at
    ±step/2, ±3 step/2, ... with a round step, the outermost at or beyond ±amax."""
    import numpy as np

    step = _nice(amax / (half_bins + 0.5))
    k = int(np.ceil(amax / step - 0.5 - 1e-9))
    k = max(k, 1)
    return step * (np.arange(-k, k + 2) - 0.5), step


def colour_scale(name, values):
    """(levels, cmap, norm, ticks, description) of a field; None when no value is finite."""
    import numpy as np
    import matplotlib
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.ticker import MaxNLocator

    v = values[np.isfinite(values)]
    if v.size == 0:
        return None
    vmin, vmax = float(v.min()) + 0.0, float(v.max()) + 0.0  # + 0.0 turns -0 into 0
    if name in DOFS:
        amax = max(abs(vmin), abs(vmax))
        if amax == 0.0:
            amax = 1.0
        levels, step = signed_levels(amax)
        base = matplotlib.colormaps[SIGNED_CMAP]
        # One colour per bin, sampled symmetrically: the middle bin (around 0) gets the neutral
        # centre colour, bins ±k the same distance from it on either side.
        nb = len(levels) - 1
        colours = base(0.5 + 0.5 * (np.arange(nb) - (nb - 1) / 2) / ((nb - 1) / 2))
        ticks = step * np.arange(-(nb - 1) // 2, (nb - 1) // 2 + 1)
        if len(ticks) > 9:
            ticks = ticks[::2] if ((len(ticks) - 1) // 2) % 2 == 0 else \
                ticks[np.abs(np.round(ticks / step)) % 2 == 0]
    else:
        top = max(1.0, vmax) if name == "damage" else (vmax if vmax > 0 else 1.0)
        levels = np.linspace(0.0, 1.0, 21) * top if name == "damage" else \
            MaxNLocator(nbins=16).tick_values(0.0, top)
        if levels[-1] < top:
            levels = np.append(levels, levels[-1] + (levels[1] - levels[0]))
        base = matplotlib.colormaps[DAMAGE_CMAP if name == "damage" else UNSIGNED_CMAP]
        nb = len(levels) - 1
        colours = base((np.arange(nb) + 0.5) / nb)
        ticks = levels[::2] if nb > 10 else levels
    levels = np.asarray(levels, dtype=float)
    cmap = ListedColormap(colours)
    norm = BoundaryNorm(levels, cmap.N)
    return dict(levels=levels, cmap=cmap, norm=norm, ticks=ticks, vmin=vmin, vmax=vmax)


def _spacing(px, py):
    """Point spacings (along px, along py): the 90th percentiles over a sample of the distance to
    the nearest neighbour lying mostly along each axis (scipy's k-d tree); else both from the
    area per point of the bounding box."""
    import numpy as np

    pts = np.stack([px, py], axis=1)
    try:
        from scipy.spatial import cKDTree

        rng = np.random.default_rng(0)
        sample = pts[rng.choice(len(pts), min(500, len(pts)), replace=False)]
        _, idx = cKDTree(pts).query(sample, k=min(9, len(pts)))
        d = np.abs(pts[idx[:, 1:]] - sample[:, None, :])  # (sample, k - 1, 2)
        out = []
        for a in (0, 1):
            along = np.where(d[..., a] > d[..., 1 - a], d[..., a], np.inf).min(axis=1)
            along = along[np.isfinite(along) & (along > 0)]
            out.append(float(np.percentile(along, 90)) if along.size else 0.0)
        if min(out) > 0:
            return out[0], out[1]
    except (ImportError, ValueError):
        pass
    w, h = float(np.ptp(px)), float(np.ptp(py))
    s = max(w, h) / max(px.size, 1) if w == 0 or h == 0 else float(np.sqrt(w * h / px.size))
    return s or 1.0, s or 1.0


def draw_part(ax, par, values, scale, tri_cache, key):
    """Draws one field on one part's panel; returns the mappable."""
    import numpy as np

    finite = np.isfinite(values)
    # Outermost edges nudged just outside the data: a triangle lying on the top level is filled.
    levels = scale["levels"].copy()
    pad = 1e-9 * (levels[-1] - levels[0])
    levels[0] -= pad
    levels[-1] += pad
    if par.kind == "3d":
        xyz = par.xyz
        c = np.clip(values, levels[0], levels[-1])
        return ax.scatter(xyz[finite, 0], xyz[finite, 1], xyz[finite, 2], c=c[finite],
                          cmap=scale["cmap"], norm=scale["norm"], s=4.0, linewidths=0,
                          depthshade=False, rasterized=True)
    u, v = par.u, par.v
    if key not in tri_cache:
        # Triangulated in true-length units (v scaled), drawn in the panel's own units.
        t = triangulation(u, v * par.aspect) if u.size <= CONTOUR_MAX_POINTS else None
        tri_cache[key] = None if t is None else \
            mtri_module().Triangulation(u, v, t.triangles, t.mask)
    tri = tri_cache[key]
    if tri is not None and not finite.all():
        bad = ~finite[tri.triangles].all(axis=1)
        mask = bad if tri.mask is None else (tri.mask | bad)
        tri = None if mask.all() else \
            mtri_module().Triangulation(tri.x, tri.y, tri.triangles, mask)
    if tri is not None:
        vals = np.clip(np.where(finite, values, 0.0), levels[0], levels[-1])
        return ax.tricontourf(tri, vals, levels=levels, cmap=scale["cmap"], norm=scale["norm"])
    # Many points (or no triangulation): a rectangle per point, of its spacings along u and v
    # (about twice as fast as contours at 10⁵ points, and as fine as the cloud).
    fig = ax.figure
    w_in = ax.get_position().width * fig.get_figwidth()
    span = max(float(np.ptp(u)), float(np.ptp(v)) * par.aspect, 1e-300)
    su, sv = _spacing(u, v * par.aspect)
    big = max(su, sv)
    size_pt = min(max(1.15 * big / span * w_in * 72.0, 0.5), 30.0)
    cell = [(-su / big, -sv / big), (su / big, -sv / big), (su / big, sv / big),
            (-su / big, sv / big)]
    c = np.clip(values[finite], levels[0], levels[-1])
    return ax.scatter(u[finite], v[finite], c=c, s=size_pt ** 2, marker=cell,
                      cmap=scale["cmap"], norm=scale["norm"], linewidths=0, rasterized=True)


def mtri_module():
    import matplotlib.tri as mtri

    return mtri


def _layout(pars):
    """(rows, cols, figsize, row height ratios) for one panel per part, in part order: the
    number of columns (1 to 3) that wastes the least of the figure and keeps it about as high
    as wide (a panel and its strips: one column; parts alike: side by side)."""
    import math
    import numpy as np

    n = len(pars)
    asp = []
    for p in pars:
        if p.kind == "3d":
            asp.append(0.8)
        else:
            w = float(np.ptp(p.u)) or 1.0
            asp.append(min(max(float(np.ptp(p.v)) * p.aspect / w, 0.1), 1.5))
    best = None
    for cols in range(1, min(n, 3) + 1):
        rows = math.ceil(n / cols)
        cell_w = 6.5 if cols == 1 else 4.8
        if cols == 1 and n == 1:  # a tall part: narrower, so that the figure stays ~9 in high
            cell_w = min(cell_w, 8.0 / max(asp[0], 1e-3))
        row_h = [max(asp[r * cols:(r + 1) * cols]) * cell_w + 0.8 for r in range(rows)]
        height, width = sum(row_h), cell_w * cols
        waste = 1.0 - sum(a * cell_w + 0.8 for a in asp) * cell_w / (height * width)
        score = waste + 0.15 * abs(math.log(height / width / 0.7)) + (0.5 if height > 16 else 0)
        if best is None or score < best[0]:
            best = (score, rows, cols, (width + 1.2, min(height + 0.8, 16.0)), row_h)
    return best[1:]


def _banner_lines(args, cols):
    import numpy as np

    lines = []
    if args.banner:
        lines.append(args.banner)
    if "damage" in cols:
        d = cols["damage"]
        n1 = int(np.sum(d >= 1.0 - 1e-12))
        if n1:
            lines.append(f"{n1} point{'s' if n1 > 1 else ''} fully detached (damage 1)")
    return lines


class FieldFigure:
    """One figure with a panel per part and a colour bar, drawn once per field: the axes, their
    ticks and the layout (matplotlib's constrained layout, run for the first field and then
    kept) are made once, which saves most of the time a figure takes."""

    def __init__(self, plt, parts, title, banner):
        import numpy as np
        import textwrap

        self.plt, self.parts, self.title = plt, parts, title
        pars = [p for _, p in parts]
        rows, ncols, (W, H), row_h = _layout(pars)
        nb = len(banner)
        self.fig = fig = plt.figure(figsize=(W, H + 0.3 * nb), layout="constrained")
        gs = fig.add_gridspec(rows + (1 if nb else 0), ncols,
                              height_ratios=([0.3 * nb] if nb else []) + row_h)
        if nb:  # the failure banner, a row of its own above the panels
            bax = fig.add_subplot(gs[0, :])
            bax.set_axis_off()
            for i, line in enumerate(banner):
                bax.text(0.5, 1.0 - (i + 0.5) / nb, textwrap.shorten(line, 160), ha="center",
                         va="center", fontsize=9, color="white", fontweight="bold",
                         transform=bax.transAxes,
                         bbox=dict(facecolor="#b00000", edgecolor="none", pad=2.5))
        self.axes = []
        for k, (pid, par) in enumerate(parts):
            cell = gs[k // ncols + (1 if nb else 0), k % ncols]
            if par.kind == "3d":
                ax = fig.add_subplot(cell, projection="3d")
                ext = np.ptp(par.xyz, axis=0)
                ax.set_box_aspect(np.maximum(ext, 1e-3 * ext.max()))
                ax.set_xlabel("x [m]", fontsize=7)
                ax.set_ylabel("y [m]", fontsize=7)
                ax.set_zlabel("z [m]", fontsize=7)
                ax.tick_params(labelsize=6)
            else:
                ax = fig.add_subplot(cell)
                ax.set_aspect(par.aspect, adjustable="box")
                ax.set_xlabel(par.labels[0], fontsize=8)
                ax.set_ylabel(par.labels[1], fontsize=8)
                ax.tick_params(labelsize=7)
                # Fixed limits (the data's, with a margin): the same for every field.
                mu = 0.02 * (float(np.ptp(par.u)) or 1.0)
                mv = 0.02 * (float(np.ptp(par.v)) or 1.0)
                ax.set_xlim(float(par.u.min()) - mu, float(par.u.max()) + mu)
                ax.set_ylim(float(par.v.min()) - mv, float(par.v.max()) + mv)
            self.axes.append(ax)
        self.rows = rows
        self.cax = None
        self.drawn = []
        self.suptitle = fig.suptitle("", fontsize=11)

    def plot(self, name, values_by_part, out_path, cache):
        import numpy as np

        allv = np.concatenate(values_by_part)
        scale = colour_scale(name, allv)
        if scale is None:
            print(f"plot_fields: {name}: no finite values, skipped", file=sys.stderr)
            return False
        for m in self.drawn:
            if hasattr(m, "remove"):
                m.remove()
            else:  # a contour set before matplotlib 3.8: its collections
                for c in m.collections:
                    c.remove()
        self.drawn = []
        mappable = None
        for k, ((pid, par), ax) in enumerate(zip(self.parts, self.axes)):
            m = draw_part(ax, par, values_by_part[k], scale, cache, pid)
            self.drawn.append(m)
            mappable = mappable or m
            fin = values_by_part[k][np.isfinite(values_by_part[k])]
            rng = f"{fin.min() + 0.0:.3g} … {fin.max() + 0.0:.3g}" if fin.size else "no values"
            label = f"part {pid}" if pid >= 0 else "all points"
            ax.set_title(f"{label}, {par.note}: {rng}" if par.note else f"{label}: {rng}",
                         fontsize=8)
        unit = UNITS.get(name, "-")
        if self.cax is None:
            # Below the panels: its tick labels' width does not move the kept layout.
            bar = self.fig.colorbar(mappable, ax=self.axes, ticks=scale["ticks"], shrink=0.8,
                                    aspect=40, location="bottom", pad=0.02)
            self.cax = bar.ax
        else:
            self.cax.cla()
            bar = self.fig.colorbar(mappable, cax=self.cax, ticks=scale["ticks"],
                                    orientation="horizontal")
        bar.set_label(f"{name} [{unit}]")
        bar.formatter.set_powerlimits((-3, 3))
        bar.update_ticks()
        head = f"{self.title}: " if self.title else ""
        self.suptitle.set_text(f"{head}{LABELS.get(name, name)} [{unit}]: min "
                               f"{scale['vmin']:.4g}, max {scale['vmax']:.4g}")
        save_atomic(self.fig, out_path, dpi=DPI)
        if self.fig.get_layout_engine() is not None:
            self.fig.set_layout_engine(None)  # keep the first field's layout (no second draw)
        return True

    def close(self):
        self.plt.close(self.fig)


def split_parts(cols, ok):
    """[(part id, indices)] in part order; one entry (-1) when there is no part column."""
    import numpy as np

    idx = np.nonzero(ok)[0]
    if "part" not in cols:
        return [(-1, idx)]
    part = cols["part"][idx]
    part = np.where(np.isfinite(part), part, -1).astype(int)
    return [(int(p), idx[part == p]) for p in np.unique(part)]


def main(argv):
    p = argparse.ArgumentParser(description="Colour maps of shell DOFs from a points.csv.")
    p.add_argument("points_csv")
    p.add_argument("outdir")
    p.add_argument("--title", default="")
    p.add_argument("--banner", default="", help="a failure note drawn on every map")
    p.add_argument("--history", default="", help="also load_displacement.png from a history.csv")
    p.add_argument("--energy", default="", help="also energy.png from an energy.csv")
    args = p.parse_args(argv)

    try:
        import matplotlib
        import numpy as np
    except ImportError as e:
        print(f"plot_fields: {e.name or 'matplotlib'} not installed; no plots written",
              file=sys.stderr)
        return 0
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    try:
        cols = read_csv(args.points_csv)
        missing = [c for c in ["x", "y", "z"] + DOFS if c not in cols]
        if missing:
            raise InputError(f"{args.points_csv}: missing columns: {', '.join(missing)}")
        if next(iter(cols.values())).size == 0:
            raise InputError(f"{args.points_csv}: no data rows")
    except InputError as e:
        print(f"plot_fields: {e}", file=sys.stderr)
        return 2
    try:
        os.makedirs(args.outdir, exist_ok=True)
    except OSError as e:
        print(f"plot_fields: {args.outdir}: cannot create: {e.strerror}", file=sys.stderr)
        return 2

    xyz = np.stack([cols["x"], cols["y"], cols["z"]], axis=1)
    ok = np.isfinite(xyz).all(axis=1)
    if not ok.all():
        print(f"plot_fields: {int((~ok).sum())} points with non-finite coordinates ignored",
              file=sys.stderr)
    if not ok.any():
        print(f"plot_fields: {args.points_csv}: no points with finite coordinates",
              file=sys.stderr)
        return 2
    parts = []
    for pid, idx in split_parts(cols, ok):
        parts.append((pid, idx, surface_param(xyz[idx])))
    cols["u_mag"] = np.sqrt(cols["ux"] ** 2 + cols["uy"] ** 2 + cols["uz"] ** 2)
    fields = list(DOFS) + ["u_mag"]
    if "damage" in cols:
        d = cols["damage"][ok]
        if np.any(d[np.isfinite(d)] != 0):
            fields.append("damage")
    banner = _banner_lines(args, cols)
    cache = {}  # triangulations per part, the figure layout
    figure = FieldFigure(plt, [(pid, par) for pid, _, par in parts], args.title, banner)

    def curves():
        """load_displacement.png / energy.png (plot_history.py); 0 or None on an error."""
        if not args.history and not args.energy:
            return 0
        import plot_history

        hist = ["--history=" + args.history] if args.history else []
        energy = ["--energy=" + args.energy] if args.energy else []
        ban = ["--banner=" + args.banner] if args.banner else []
        rc = plot_history.main([args.outdir, "--title=" + args.title] + hist + energy + ban)
        plt.close("all")
        return 0 if rc == 0 else None

    def plot(names, with_curves=False):
        """Plots these fields (and the curves); returns how many maps were written, or None on
        an error."""
        if with_curves and curves() is None:
            return None
        n = 0
        for name in names:
            out = os.path.join(args.outdir, f"{name}.png")
            try:
                n += bool(figure.plot(name, [cols[name][idx] for _, idx, _ in parts], out, cache))
            except OSError as e:
                print(f"plot_fields: {out}: cannot write: {e.strerror}", file=sys.stderr)
                return None
        return n

    # The first field lays the figure out (and triangulates the parts); with two free cores the
    # others are shared with a forked copy of this process, which has all of that already.
    written = plot(fields[:1])
    rest = fields[1:]
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    child = 0
    if written is not None and cores > 1 and len(rest) >= 4 and hasattr(os, "fork"):
        sys.stdout.flush()
        sys.stderr.flush()
        try:
            child = os.fork()
        except OSError:
            child = -1
        if child == 0:  # the copy: every other field, its count as the exit status
            code = 200
            try:
                n = plot(rest[1::2], with_curves=True)
                code = 200 if n is None else n
            finally:
                sys.stderr.flush()
                os._exit(code)
    mine = rest[0::2] if child > 0 else rest
    if written is not None:
        n = plot(mine, with_curves=child <= 0)
        written = None if n is None else written + n
    if child > 0:
        _, status = os.waitpid(child, 0)
        code = os.WEXITSTATUS(status) if os.WIFEXITED(status) else 200
        written = None if written is None or code >= 200 else written + code
    figure.close()
    if written is None:
        return 2
    print(f"plot_fields: wrote {written} plots to {args.outdir}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
