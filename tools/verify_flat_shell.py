#!/usr/bin/python3
"""Verification report for the seed's §7.1 flat shell: pdshell against the CalculiX reference.

usage: verify_flat_shell.py [--pdshell build/app/pdshell] [--work /tmp/pdshell_verify]
                            [--sizes 50,100,150] [--reuse] [--md docs/verification.md]
                            [--img docs/img]

Runs pdshell on examples/01_flat_shell/case.yaml (L/h = 10) and thin.yaml (L/h = 100) at the
given N x N resolutions (PD outputs go under --work, outside the repository), compares all six
DOFs with tests/reference/flat_shell_L{10,100}_ccx.csv (FEA interpolated bilinearly to the PD
material points, by hand: numpy only, no scipy), draws the profile plots (seed Figs. 18-19),
colour maps and error maps, and writes docs/verification.md. --reuse skips a run whose
points.csv and summary.json already exist for that case and N.

Needs /usr/bin/python3 with numpy and matplotlib. Exits 2 on a failed run or bad input.
"""

import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import time

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOFS = ["ux", "uy", "uz", "rx", "ry", "rz"]
UNITS = {"ux": "m", "uy": "m", "uz": "m", "rx": "rad", "ry": "rad", "rz": "rad"}
L = W = 1.0
M_HORIZON = 3.015
CASES = [
    dict(key="L10", yaml="examples/01_flat_shell/case.yaml",
         ref="tests/reference/flat_shell_L10_ccx.csv",
         title="L/h = 10 (h = 0.1 m, px = 1e7 N/m, pz = -1e7 N/m)"),
    dict(key="L100", yaml="examples/01_flat_shell/thin.yaml",
         ref="tests/reference/flat_shell_L100_ccx.csv",
         title="L/h = 100 (h = 0.01 m, px = 1e2 N/m, pz = -1e2 N/m)"),
]
DPI = 100


class Fail(Exception):
    pass


# ----------------------------------------------------------------------------- data

def read_csv(path):
    """{column: float array} from a CSV file with a header line."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            header = [c.strip() for c in next(csv.reader(f))]
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, StopIteration, ValueError) as e:
        raise Fail(f"{path}: cannot read: {e}")
    if data.shape[1] != len(header):
        raise Fail(f"{path}: {data.shape[1]} columns, header has {len(header)}")
    return {name: data[:, j] for j, name in enumerate(header)}


class Grid:
    """Fields on a complete regular x-y grid (FEA nodes or PD cell centres), with bilinear
    interpolation written out by hand (no scipy)."""

    def __init__(self, cols, path):
        x, y = cols["x"], cols["y"]
        self.xs, self.ys = np.unique(x), np.unique(y)
        if self.xs.size * self.ys.size != x.size:
            raise Fail(f"{path}: not a complete regular grid "
                       f"({self.xs.size} x {self.ys.size} != {x.size} points)")
        i = np.searchsorted(self.xs, x)
        j = np.searchsorted(self.ys, y)
        self.f = {}
        for name in DOFS:
            if name not in cols:
                raise Fail(f"{path}: no column {name}")
            g = np.full((self.ys.size, self.xs.size), np.nan)
            g[j, i] = cols[name]
            if np.isnan(g).any():
                raise Fail(f"{path}: grid has duplicate or missing nodes")
            self.f[name] = g

    def clamp(self, x, y):
        return (np.clip(x, self.xs[0], self.xs[-1]), np.clip(y, self.ys[0], self.ys[-1]))

    def interp(self, name, x, y):
        """Bilinear interpolation at (x, y); points outside the grid are moved onto it."""
        x, y = self.clamp(np.asarray(x, float), np.asarray(y, float))
        xs, ys, g = self.xs, self.ys, self.f[name]
        i = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, xs.size - 2)
        j = np.clip(np.searchsorted(ys, y, side="right") - 1, 0, ys.size - 2)
        tx = (x - xs[i]) / (xs[i + 1] - xs[i])
        ty = (y - ys[j]) / (ys[j + 1] - ys[j])
        return ((1 - tx) * (1 - ty) * g[j, i] + tx * (1 - ty) * g[j, i + 1] +
                (1 - tx) * ty * g[j + 1, i] + tx * ty * g[j + 1, i + 1])


def interpolation_error(fea):
    """Bilinear interpolation error of the reference grid, estimated by interpolating from every
    second node to the others (error ~ spacing^2, so the full grid's is about a quarter)."""
    xs, ys = fea.xs[::2], fea.ys[::2]
    X, Y = np.meshgrid(xs, ys)
    sub_cols = {"x": X.ravel(), "y": Y.ravel()}
    for name in DOFS:
        sub_cols[name] = fea.f[name][::2, ::2].ravel()
    sub = Grid(sub_cols, "subgrid")
    X, Y = np.meshgrid(fea.xs, fea.ys)
    out = {}
    for name in DOFS:
        ref = fea.f[name]
        est = sub.interp(name, X, Y)
        out[name] = 0.25 * np.linalg.norm(est - ref) / np.linalg.norm(ref)
    return out


# ----------------------------------------------------------------------------- runs

def run_pd(pdshell, case, n, work, reuse, extra=(), tag=""):
    out = os.path.join(work, f"{case['key']}_N{n}{tag}")
    pts, summ = os.path.join(out, "points.csv"), os.path.join(out, "summary.json")
    wall = None
    if not (reuse and os.path.exists(pts) and os.path.exists(summ)):
        cmd = [pdshell, "run", os.path.join(ROOT, case["yaml"]), "-o", out, "--set",
               f"shell.geometry.nx={n}", f"shell.geometry.ny={n}", "output.plots=false", *extra]
        print("verify_flat_shell: " + " ".join(cmd), file=sys.stderr, flush=True)
        t0 = time.monotonic()
        r = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True)
        wall = time.monotonic() - t0
        if r.returncode != 0:
            raise Fail(f"pdshell failed (rc {r.returncode}) for {case['key']} N={n}:\n"
                       f"{r.stdout[-3000:]}")
        with open(os.path.join(out, "pdshell.log"), "w") as f:
            f.write(r.stdout)
        with open(os.path.join(out, "wall_s.txt"), "w") as f:
            f.write(f"{wall:.3f}\n")
    elif os.path.exists(os.path.join(out, "wall_s.txt")):
        with open(os.path.join(out, "wall_s.txt")) as f:
            wall = float(f.read())
    with open(summ) as f:
        summary = json.load(f)
    if summary.get("points") != n * n:
        raise Fail(f"{summ}: {summary.get('points')} points, expected {n * n}")
    cols = read_csv(pts)
    return dict(n=n, dir=out, summary=summary, wall=wall, cols=cols, grid=Grid(cols, pts))


# ----------------------------------------------------------------------------- measures

def rel_l2(a, b, mask=None):
    if mask is not None:
        a, b = a[mask], b[mask]
    nb = np.linalg.norm(b)
    return float(np.linalg.norm(a - b) / nb) if nb > 0 else float("nan")


def regions(x, y, n):
    d = M_HORIZON / n
    return {
        "interior [0.1, 0.9]²": (x >= 0.1) & (x <= 0.9) & (y >= 0.1) & (y <= 0.9),
        "clamp strip x < 0.1": x < 0.1,
        "clamp layer x < δ": x < d,
        "free-edge layers (y < δ or y > W − δ, x ≥ 0.1)": ((y < d) | (y > W - d)) & (x >= 0.1),
        "loaded-edge layer x > L − δ (0.1 ≤ y ≤ 0.9)": (x > L - d) & (y >= 0.1) & (y <= 0.9),
    }


def rz_fd(run):
    """½(∂uy/∂x − ∂ux/∂y) of PD's own u, v on its grid, by the same second-order finite
    differences as the FEA rz (central inside, one-sided at the edges), at the PD points."""
    g = run["grid"]
    rz = 0.5 * (np.gradient(g.f["uy"], g.xs, axis=1, edge_order=2) -
                np.gradient(g.f["ux"], g.ys, axis=0, edge_order=2))
    x, y = run["cols"]["x"], run["cols"]["y"]
    return rz[np.searchsorted(g.ys, y), np.searchsorted(g.xs, x)]


def compare(run, fea):
    x, y = run["cols"]["x"], run["cols"]["y"]
    pd = {q: run["cols"][q] for q in DOFS}
    ref = {q: fea.interp(q, x, y) for q in DOFS}
    err = {q: rel_l2(pd[q], ref[q]) for q in DOFS}
    reg = {}
    for name, m in regions(x, y, run["n"]).items():
        reg[name] = {q: rel_l2(pd[q], ref[q], m) for q in DOFS}
    inner = regions(x, y, run["n"])["interior [0.1, 0.9]²"]
    # Least-squares scale PD ≈ s·FEA in the interior and what is left after scaling.
    scale = {}
    for q in DOFS:
        a, b = pd[q][inner], ref[q][inner]
        s = float(a @ b / (b @ b))
        scale[q] = (s, float(np.linalg.norm(a - s * b) / np.linalg.norm(b)))
    rzf = rz_fd(run)
    rzdiag = dict(fd_vs_fea_all=rel_l2(rzf, ref["rz"]),
                  fd_vs_fea_inner=rel_l2(rzf, ref["rz"], inner),
                  dof_vs_fd_all=rel_l2(pd["rz"], rzf),
                  dof_vs_fd_inner=rel_l2(pd["rz"], rzf, inner))
    return dict(err=err, reg=reg, scale=scale, rz=rzdiag, ref=ref)


def pointwise(run, fea, xq, yq):
    """Seed Eq. 59 at (xq, yq): PD at the nearest material-point location (x* = xq moved onto
    the PD point grid, i.e. L − Δ/2 for xq = L; y = W/2 by linear interpolation between the two
    rows of points beside it), FEA at the same location and at (xq, yq) itself."""
    g = run["grid"]
    xs, ys = g.clamp(np.array([xq]), np.array([yq]))
    out = {"x*": float(xs[0])}
    for q in ("ux", "uz", "ry"):
        p = float(g.interp(q, xs, ys)[0])
        f_same = float(fea.interp(q, xs, ys)[0])
        f_exact = float(fea.interp(q, np.array([xq]), np.array([yq]))[0])
        out[q] = dict(pd=p, fea=f_same, fea_exact=f_exact,
                      rel=(p - f_same) / f_same, rel_exact=(p - f_exact) / f_exact)
    return out


# ----------------------------------------------------------------------------- plots

MARK = ["o", "s", "^", "D"]
COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:red"]


def savefig(fig, path):
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def line_values(grid, q, fixed, value):
    """PD values along the line fixed = value at the PD points' abscissae (linear interpolation
    between the two rows / columns of points beside the line)."""
    if fixed == "y":
        s = grid.xs
        return s, grid.interp(q, s, np.full_like(s, value))
    s = grid.ys
    return s, grid.interp(q, np.full_like(s, value), s)


def plot_profiles(runs, fea, fixed, value, fields, title, path):
    fig, axes = plt.subplots(len(fields), 2, figsize=(10, 2.3 * len(fields) + 0.6),
                             sharex=True, squeeze=False,
                             gridspec_kw=dict(width_ratios=[1.35, 1]))
    s_f = np.linspace(0, 1, 801)
    for r, q in enumerate(fields):
        ax, axd = axes[r]
        line = np.full_like(s_f, value)
        fx, fy = (s_f, line) if fixed == "y" else (line, s_f)
        ref = fea.interp(q, fx, fy)
        scale = np.abs(ref).max()
        ax.plot(s_f, ref, "-", color="black", lw=1.6, label="FEA (CalculiX S8R)")
        for k, run in enumerate(runs):
            s, v = line_values(run["grid"], q, fixed, value)
            every = max(1, run["n"] // 25)
            ax.plot(s, v, ls="-", lw=0.6, marker=MARK[k % 4], ms=4, mfc="none",
                    markevery=(k * every // len(runs), every), color=COLORS[k % 4],
                    label=f"PD N = {run['n']}")
            fs = fea.interp(q, *((s, np.full_like(s, value)) if fixed == "y"
                                 else (np.full_like(s, value), s)))
            axd.plot(s, 100 * (v - fs) / scale, "-", lw=1.0, color=COLORS[k % 4],
                     label=f"N = {run['n']}")
        ax.set_ylabel(f"{q} [{UNITS[q]}]")
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
        axd.set_ylabel("(PD − FEA)/max|FEA| [%]", fontsize="small")
        axd.axhline(0, color="black", lw=0.6)
        for a in (ax, axd):
            a.grid(True, alpha=0.3)
        if r == 0:
            ax.legend(fontsize="x-small", loc="best")
            axd.legend(fontsize="x-small", loc="best")
    along = "x" if fixed == "y" else "y"
    for a in axes[-1]:
        a.set_xlabel(f"{along} [m]")
    fig.suptitle(f"{title}: along {fixed} = {value:g}", fontsize="medium")
    fig.tight_layout()
    return savefig(fig, path)


def plot_uz_maps(run, fea, title, path):
    g = run["grid"]
    pd, ref = g.f["uz"], fea.f["uz"]
    lo, hi = min(pd.min(), ref.min()), max(pd.max(), ref.max())
    levels = np.linspace(lo, hi, 21)
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.9))
    for ax, (xs, ys, v, name) in zip(axes[:2], [(g.xs, g.ys, pd, f"PD, N = {run['n']}"),
                                                 (fea.xs, fea.ys, ref, "FEA (CalculiX S8R)")]):
        cs = ax.contourf(xs, ys, v, levels=levels, cmap="viridis")
        ax.set_title(f"uz [m]: {name}", fontsize="medium")
    fig.colorbar(cs, ax=axes[:2].tolist(), shrink=0.9, format="%.3g")
    X, Y = np.meshgrid(g.xs, g.ys)
    d = 100 * (pd - fea.interp("uz", X, Y)) / np.abs(ref).max()
    lim = np.abs(d).max()
    im = axes[2].imshow(d, origin="lower", extent=[0, L, 0, W], cmap=plt.get_cmap("RdBu_r", 24),
                        vmin=-lim, vmax=lim, interpolation="nearest")
    axes[2].set_title("(PD − FEA)/max|uz_FEA| [%]", fontsize="medium")
    fig.colorbar(im, ax=axes[2], shrink=0.9)
    for ax in axes:
        ax.set_aspect("equal")
        ax.set_xlim(0, L)
        ax.set_ylim(0, W)
        ax.set_xlabel("x [m]")
    axes[0].set_ylabel("y [m]")
    fig.suptitle(title, fontsize="medium")
    return savefig(fig, path)


def plot_error_maps(run, fea, title, path):
    g = run["grid"]
    X, Y = np.meshgrid(g.xs, g.ys)
    fig, axes = plt.subplots(2, 3, figsize=(11, 7))
    for ax, q in zip(axes.ravel(), DOFS):
        ref = fea.interp(q, X, Y)
        d = 100 * (g.f[q] - ref) / np.abs(fea.f[q]).max()
        lim = float(np.percentile(np.abs(d), 99.5))
        im = ax.imshow(d, origin="lower", extent=[0, L, 0, W], cmap=plt.get_cmap("RdBu_r", 24),
                       vmin=-lim, vmax=lim, interpolation="nearest")
        clipped = " (clipped)" if np.abs(d).max() > lim * 1.001 else ""
        ax.set_title(f"{q}: max |d| = {np.abs(d).max():.3g} %{clipped}", fontsize="small")
        ax.set_aspect("equal")
        fig.colorbar(im, ax=ax, shrink=0.8)
    fig.suptitle(f"{title}, N = {run['n']}: (PD − FEA) / max|FEA| per DOF [%]\n"
                 "colour range: 99.5th percentile of |d|", fontsize="medium")
    fig.tight_layout()
    return savefig(fig, path)


def plot_convergence(results, path):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharey=True)
    for ax, (case, res) in zip(axes, results):
        ns = [r["n"] for r in res["runs"]]
        for k, q in enumerate(DOFS):
            e = [c["err"][q] for c in res["cmp"]]
            ax.loglog(ns, e, marker=MARK[k % 4], ls="-", label=q)
        ref = res["cmp"][0]["err"]["uz"]
        ax.loglog(ns, [ref * ns[0] / n for n in ns], "k:", lw=0.8, label="∝ 1/N")
        ax.set_title(case["key"] + ": " + case["title"].split(" (")[0], fontsize="medium")
        ax.set_xlabel("N (points per side)")
        ax.xaxis.set_major_locator(matplotlib.ticker.FixedLocator(ns))
        ax.xaxis.set_major_formatter(matplotlib.ticker.FixedFormatter([str(n) for n in ns]))
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("relative L2 error e")
    axes[1].legend(fontsize="small", ncol=1, loc="center left", bbox_to_anchor=(1.02, 0.5))
    fig.tight_layout()
    return savefig(fig, path)


# ----------------------------------------------------------------------------- report

def pct(v, digits=2):
    return f"{100 * v:.{digits}f}"


def trend_word(es):
    """falls / rises (monotone, last/first beyond 0.8-1.25), flat (all within a factor 1.25),
    else non-monotone."""
    r = es[-1] / es[0]
    mono_down = all(b < a for a, b in zip(es, es[1:]))
    mono_up = all(b > a for a, b in zip(es, es[1:]))
    if mono_down and r < 0.8:
        return "falls"
    if mono_up and r > 1.25:
        return "rises"
    if max(es) / min(es) <= 1.25:
        return "flat"
    return "non-monotone"


def trend(es):
    return f"{trend_word(es)} (×{es[-1] / es[0]:.2f})"


def lattice_constants():
    """Effective in-plane constants of the lattice at ν = 0.45 from the measured energy ratios
    (uniaxial strain: C11; biaxial: C11 + C12), in units of E."""
    nu = 0.45
    c11, c12 = 1 / (1 - nu * nu), nu / (1 - nu * nu)
    c11p = 1.0239 * c11
    c12p = 1.0099 * (c11 + c12) - c11p
    nu_eff = c12p / c11p
    e_eff = c11p - c12p * c12p / c11p
    return nu_eff, e_eff


def binary_id(path):
    """(sha256 prefix, modification time) of the pdshell binary."""
    import hashlib
    with open(path, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()[:12]
    mtime = time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime(os.path.getmtime(path)))
    return digest, mtime


def lattice_moments(ms=(3.015, 4.015, 5.015, 6.015)):
    """Fourth bond moments of the square lattice, Σξc⁴ and Σξc²s² over the family (ξ in units
    of Δx), as fractions of the isotropic integrals πm³/4 and πm³/12."""
    out = []
    for m in ms:
        k = int(m) + 1
        i, j = np.meshgrid(np.arange(-k, k + 1), np.arange(-k, k + 1))
        r = np.hypot(i, j)
        sel = (r > 0) & (r <= m)
        r, c, sn = r[sel], i[sel] / r[sel], j[sel] / r[sel]
        out.append((m, float(np.sum(r * c**4) / (np.pi * m**3 / 4)),
                    float(np.sum(r * c**2 * sn**2) / (np.pi * m**3 / 12))))
    return out


def git_info():
    def out(*args):
        try:
            return subprocess.run(["git", *args], cwd=ROOT, stdout=subprocess.PIPE,
                                  stderr=subprocess.DEVNULL, text=True).stdout.strip()
        except OSError:
            return ""
    head = out("rev-parse", "--short", "HEAD") or "unknown"
    dirty = out("status", "--porcelain", "--", "src", "app")
    return head, bool(dirty)


def write_report(md_path, img_dir, results, interp_err, sizes, t_total, binid, tol_check):
    rel_img = os.path.relpath(img_dir, os.path.dirname(md_path))
    head, dirty = git_info()
    nu_eff, e_eff = lattice_constants()
    lines = []
    w = lines.append

    w("# Verification: flat shell (seed §7.1) against CalculiX")
    w("")
    w("Generated by `tools/verify_flat_shell.py` (run it with `/usr/bin/python3` from the "
      f"repository root; it runs pdshell {2 * len(sizes) + 1} times, under a minute on 2 "
      "cores). Do not edit by hand: rerun the script. Numbers below are from pdshell at commit "
      f"`{head}`{' (with uncommitted changes in src/ or app/)' if dirty else ''}, binary "
      f"`build/app/pdshell` sha256 `{binid[0]}…` built {binid[1]}; "
      f"the whole script took {t_total:.0f} s.")
    w("")
    w("## What is compared")
    w("")
    w("* **Case** (seed §7.1, docs/model.md §11): square plate L = W = 1 m, E = 200 GPa, ν = 0.45, "
      "left edge x = 0 clamped, uniform line loads on the right edge x = L: px (+x) and pz (−z).")
    w("  Two thicknesses: L/h = 10 (`examples/01_flat_shell/case.yaml`, h = 0.1 m, "
      "px = 1e7 N/m, pz = −1e7 N/m) and L/h = 100 (`examples/01_flat_shell/thin.yaml`, "
      "h = 0.01 m, px = 1e2 N/m, pz = −1e2 N/m).")
    w(f"* **PD** (pdshell, implicit static solver): N × N cell-centred material points, "
      f"N = {', '.join(map(str, sizes))}, spacing Δ = 1/N, points at ((i + ½)Δ, (j + ½)Δ); "
      "horizon δ = 3.015Δ, k0 = 1, no surface or volume correction; the clamp is 4 fictitious "
      "columns (≥ δ) at x < 0 with all DOFs zero; the edge load acts as p/Δ on the last column.")
    w("* **FEA** (`tests/reference/flat_shell_L10_ccx.csv`, `..._L100_ccx.csv`, see "
      "`tools/fea/README.md`): CalculiX 2.20 S8R shells, 170 × 160 elements graded towards the "
      "clamp, output on the 81 × 81 corner-node grid (spacing 0.0125 m). Mid-surface "
      "displacements; ry = (ux_top − ux_bot)/h, rx = −(uy_top − uy_bot)/h. "
      "**rz is not an FEA DOF**: it is ½(∂uy/∂x − ∂ux/∂y) of the mid-surface field by finite "
      "differences. The expanded-solid model has an effective transverse shear factor ks = 1 "
      "(PD uses ks = 5/6; the difference is about 0.2 % of uz at L/h = 10).")
    w("* The seed compared against ANSYS SHELL181 at 150 × 150 and reported < 3 % at "
      "(3L/4, W/2) (its Fig. 11) and < 3.71 % for the thin cases; its Figs. 18–19 are the "
      "profiles reproduced below.")
    w("")
    w("## How")
    w("")
    w("* The FEA fields are interpolated **bilinearly** on their 81 × 81 grid to every PD "
      "material point (written out with numpy; scipy is not used). Interpolation error of "
      "the reference grid (estimated from every second node, scaled by ¼ for the full grid), "
      "relative L2:")
    for case, res in results:
        ie = interp_err[case["key"]]
        w(f"  {case['key']}: " + ", ".join(f"{q} {ie[q]:.1e}" for q in DOFS) + ".")
    w("  It is well below the PD–FEA differences (for rz about ten times below).")
    w("* **Relative L2 error** over the PD material points (all of equal area): "
      "e = ‖q_PD − q_FEA‖ / ‖q_FEA‖, for each DOF q.")
    w("* The same measure over **regions**: the interior window [0.1, 0.9]², the clamp strip "
      "x < 0.1 (fixed width), the clamp layer x < δ, the free-edge layers within δ of y = 0 "
      "and y = W, and the loaded-edge layer x > L − δ (layers of width δ shrink with N).")
    w("* **Pointwise, seed Eq. 59**: |q_FEA − q_PD| / |q_FEA| in %, at (L, W/2) and "
      "(3L/4, W/2), for ux, uz, ry (uy, rx and rz are antisymmetric about y = W/2 and vanish "
      "there). No PD point lies on x = L or on y = W/2 (N is even): PD is taken at the "
      "nearest point location x* (x* = L − Δ/2 for x = L) and interpolated linearly between "
      "the two rows beside y = W/2; FEA is interpolated to the same (x*, W/2) "
      "(\"co-located\"). The table also gives the difference to FEA at exactly (L, W/2), "
      "which adds the offset Δ/2. Signed values are shown: (q_PD − q_FEA)/q_FEA, positive = "
      "PD larger in magnitude (softer); Eq. 59 is the absolute value.")
    w("")
    w("## Results")
    w("")
    w("### Solver runs")
    w("")
    w("From each run's `summary.json` (times in s; wall = the whole pdshell process as timed "
      "by the script, blank if reused from an earlier run).")
    w("")
    w("| case | N | points | fictitious | bonds | DOFs | solver | iterations | final residual "
      "| setup_wall_s | solve_wall_s | wall |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for case, res in results:
        for run in res["runs"]:
            s = run["summary"]
            wall = f"{run['wall']:.1f}" if run["wall"] is not None else ""
            w(f"| {case['key']} | {run['n']} | {s.get('points')} | "
              f"{s.get('fictitious_points', '')} | {s.get('bonds')} | {s.get('dofs', '')} | "
              f"{s.get('solver')} | {s.get('iterations')} | {s.get('final_residual', 0):.2e} | "
              f"{s.get('setup_wall_s', 0):.2f} | {s.get('solve_wall_s', 0):.2f} | {wall} |")
    w("")
    w("(`setup_wall_s` is the preconditioner set-up time reported by the solver and is part "
      "of `solve_wall_s`.)")
    w("")
    w("### Relative L2 errors, all material points")
    w("")
    for case, res in results:
        w(f"**{case['key']}: {case['title']}**, e in %:")
        w("")
        w("| N | " + " | ".join(DOFS) + " |")
        w("|---" * (len(DOFS) + 1) + "|")
        for run, c in zip(res["runs"], res["cmp"]):
            w(f"| {run['n']} | " + " | ".join(pct(c["err"][q]) for q in DOFS) + " |")
        es = {q: [c["err"][q] for c in res["cmp"]] for q in DOFS}
        w(f"| trend {sizes[0]}→{sizes[-1]} | " + " | ".join(trend(es[q]) for q in DOFS) + " |")
        w("")
    w("![relative L2 error against N](" + f"{rel_img}/verify_convergence.png)")
    w("")
    w("### Errors by region")
    w("")
    w("Relative L2 error in % over the points of each region (each region normalised by its "
      "own ‖q_FEA‖).")
    w("")
    for case, res in results:
        w(f"**{case['key']}**:")
        w("")
        w("| region | N | " + " | ".join(DOFS) + " |")
        w("|---" * (len(DOFS) + 2) + "|")
        for name in res["cmp"][0]["reg"]:
            for run, c in zip(res["runs"], res["cmp"]):
                w(f"| {name} | {run['n']} | " +
                  " | ".join(pct(c["reg"][name][q], 1) for q in DOFS) + " |")
        w("")
    w("### Interior: a uniform scale, not a shape error")
    w("")
    w("Least-squares factor s with q_PD ≈ s·q_FEA over the interior window [0.1, 0.9]², and "
      "the relative L2 error that remains after scaling (in %), at each N:")
    w("")
    w("| case | N | " + " | ".join(f"{q}: s (rest %)" for q in DOFS) + " |")
    w("|---" * (len(DOFS) + 2) + "|")
    for case, res in results:
        for run, c in zip(res["runs"], res["cmp"]):
            w(f"| {case['key']} | {run['n']} | " + " | ".join(
                f"{c['scale'][q][0]:.4f} ({pct(c['scale'][q][1], 1)})" for q in DOFS) + " |")
    w("")
    w("### Drilling rotation rz")
    w("")
    w("rz_FD = ½(∂uy/∂x − ∂ux/∂y) of PD's *own* u, v, by the same finite differences as the "
      "FEA rz, separates the in-plane field's error from the drilling DOF's (relative L2, %):")
    w("")
    w("| case | N | rz DOF vs FEA: all | interior | rz_FD vs FEA: all | interior "
      "| rz DOF vs rz_FD: all | interior |")
    w("|---|---|---|---|---|---|---|---|")
    for case, res in results:
        for run, c in zip(res["runs"], res["cmp"]):
            z = c["rz"]
            w(f"| {case['key']} | {run['n']} | {pct(c['err']['rz'], 1)} | "
              f"{pct(c['reg']['interior [0.1, 0.9]²']['rz'], 1)} | {pct(z['fd_vs_fea_all'], 1)} | "
              f"{pct(z['fd_vs_fea_inner'], 1)} | {pct(z['dof_vs_fd_all'], 2)} | "
              f"{pct(z['dof_vs_fd_inner'], 3)} |")
    w("")
    w("### Pointwise errors, seed Eq. 59")
    w("")
    for case, res in results:
        w(f"**{case['key']}**, (q_PD − q_FEA)/q_FEA in % (co-located: FEA at (x*, W/2); "
          "FEA at point: FEA at the nominal point itself):")
        w("")
        w("| N | point | x* | ux, co-located | uz, co-located | ry, co-located "
          "| ux, FEA at point | uz, FEA at point | ry, FEA at point |")
        w("|---|---|---|---|---|---|---|---|---|")
        for label in ("(L, W/2)", "(3L/4, W/2)"):
            for run, p in zip(res["runs"], res["pts"][label]):
                w(f"| {run['n']} | {label} | {p['x*']:.4f} | " +
                  " | ".join(f"{100 * p[q]['rel']:+.2f}" for q in ("ux", "uz", "ry")) + " | " +
                  " | ".join(f"{100 * p[q]['rel_exact']:+.2f}" for q in ("ux", "uz", "ry")) +
                  " |")
        w("")
        last = res["pts"]["(L, W/2)"][-1]
        w(f"Values at N = {res['runs'][-1]['n']}, x* = {last['x*']:.4f}: " + "; ".join(
            f"{q} PD {last[q]['pd']:.5g}, FEA {last[q]['fea']:.5g} (FEA at x = L: "
            f"{last[q]['fea_exact']:.5g})" for q in ("ux", "uz", "ry")) + ".")
        w("")
    w("### Profiles (seed Figs. 18–19)")
    w("")
    w("Left: PD at every resolution (markers on every few points) and FEA (line). Right: the "
      "difference PD − FEA, divided by the largest |FEA| on the line (uz is negative, so a "
      "positive uz difference means PD deflects less). PD values on the line are interpolated "
      "linearly between the two rows (columns) of points beside it. The x = L/2 figure adds rz, "
      "which the seed's Fig. 19 does not show.")
    w("")
    for case, res in results:
        w(f"![{case['key']} along y = W/2]({rel_img}/verify_{case['key']}_y05.png)")
        w("")
        w(f"![{case['key']} along x = L/2]({rel_img}/verify_{case['key']}_x05.png)")
        w("")
    w(f"### Colour maps of uz at N = {sizes[-1]}")
    w("")
    for case, res in results:
        w(f"![{case['key']} uz PD vs FEA]({rel_img}/verify_{case['key']}_uz_map.png)")
        w("")
    w(f"### Where the differences are: all six DOFs at N = {sizes[-1]}")
    w("")
    for case, res in results:
        w(f"![{case['key']} error maps]({rel_img}/verify_{case['key']}_error_maps.png)")
        w("")

    # ---------------------------------------------------------------- discussion
    r10, r100 = results[0][1], results[1][1]

    def e(res, q, k):
        return pct(res["cmp"][k]["err"][q], 1)

    def s(res, q, k=-1):
        return res["cmp"][k]["scale"][q][0]

    def reg(res, name, q, k):
        return pct(res["cmp"][k]["reg"][name][q], 1)

    def series(res, q):
        return " → ".join(pct(c["err"][q], 2) for c in res["cmp"])

    def p59(res, label, q, k=-1):
        return f"{100 * abs(res['pts'][label][k][q]['rel']):.2f}"

    inner, clamp, clampd = ("interior [0.1, 0.9]²", "clamp strip x < 0.1", "clamp layer x < δ")
    free = "free-edge layers (y < δ or y > W − δ, x ≥ 0.1)"
    loaded = "loaded-edge layer x > L − δ (0.1 ≤ y ≤ 0.9)"
    n0, n1 = sizes[0], sizes[-1]
    rests = [res["cmp"][-1]["scale"][q][1] for res in (r10, r100) for q in DOFS[:5]]
    rest_lo, rest_hi = min(rests), max(rests)
    thin_thick = max(abs(r10["cmp"][-1]["err"][q] - r100["cmp"][-1]["err"][q])
                     for q in ("uz", "rx", "ry"))
    w("## Discussion")
    w("")
    w(f"**Summary.** At the seed's resolution (N = {n1}) pdshell agrees with the CalculiX "
      f"reference to {e(r10, 'uz', -1)} % (L/h = 10) and {e(r100, 'uz', -1)} % (L/h = 100) "
      f"in uz, {e(r10, 'ry', -1)} / {e(r100, 'ry', -1)} % in ry and {e(r10, 'ux', -1)} / "
      f"{e(r100, 'ux', -1)} % in ux, but only to {e(r10, 'uy', -1)} / {e(r100, 'uy', -1)} % "
      f"in uy, {e(r10, 'rx', -1)} / {e(r100, 'rx', -1)} % in rx and {e(r10, 'rz', -1)} / "
      f"{e(r100, 'rz', -1)} % in rz (relative L2 over all points). The profiles look like the "
      "seed's Figs. 18–19 (\"agree very well\"), and the seed's pointwise criterion holds: "
      f"at (3L/4, W/2) Eq. 59 gives ux {p59(r10, '(3L/4, W/2)', 'ux')}, uz "
      f"{p59(r10, '(3L/4, W/2)', 'uz')}, ry {p59(r10, '(3L/4, W/2)', 'ry')} % (L/h = 10) and "
      f"{p59(r100, '(3L/4, W/2)', 'ux')}, {p59(r100, '(3L/4, W/2)', 'uz')}, "
      f"{p59(r100, '(3L/4, W/2)', 'ry')} % (L/h = 100), below the seed's 3 % (ux only just, "
      "and rising with N). But refinement at fixed m = δ/Δ = 3.015 does **not** make the "
      "errors go to zero. It shrinks the boundary layer at the clamp, and what is left is an "
      "N-independent error of the interior: the elastic constants of the 28-neighbour lattice "
      "differ from the isotropic ones.")
    w("")
    w(f"**Trends, N = {' → '.join(map(str, sizes))}** (relative L2, all points, %):")
    w("")
    groups = {}
    for q in DOFS:
        w(f"* {q}: L/h = 10 {series(r10, q)}, {trend([c['err'][q] for c in r10['cmp']])}; "
          f"L/h = 100 {series(r100, q)}, {trend([c['err'][q] for c in r100['cmp']])}.")
        for name, res in (("L/h = 10", r10), ("L/h = 100", r100)):
            groups.setdefault(trend_word([c["err"][q] for c in res["cmp"]]), []).append(
                f"{q} ({name})")
    w("")
    w("In short: " + "; ".join(f"{word}: {', '.join(groups[word])}"
                               for word in ("falls", "non-monotone", "flat", "rises")
                               if word in groups) + ".")
    w("")
    w("**Two error sources of opposite sign.** (1) The clamp. The fictitious-layer clamp is "
      "softer than the FEA clamp: PD/FEA > 1 near x = 0 in the profiles (right-hand panels), "
      "and since uz and ry accumulate the rotation of the clamp region, that softness "
      "adds a deflection along the whole plate. Within the layer x < δ the error keeps "
      f"its size (L/h = 10: ux {reg(r10, clampd, 'ux', 0)} / {reg(r10, clampd, 'ux', -1)} %, "
      f"ry {reg(r10, clampd, 'ry', 0)} / {reg(r10, clampd, 'ry', -1)} % at N = {n0} / {n1}): a "
      "boundary layer of fixed shape in units of δ, whose width and weight fall like "
      f"δ ∝ 1/N. Over the fixed strip x < 0.1 it falls about like 1/N (ux "
      f"{reg(r10, clamp, 'ux', 0)} → {reg(r10, clamp, 'ux', -1)} %, ry "
      f"{reg(r10, clamp, 'ry', 0)} → {reg(r10, clamp, 'ry', -1)} %). At L/h = 100 the clamp "
      f"strip's bending errors are not monotone (rx {reg(r100, clamp, 'rx', 0)} → "
      f"{reg(r100, clamp, 'rx', 1)} → {reg(r100, clamp, 'rx', -1)} %); a plausible reason, not "
      "tested here, is that δ/h goes 6 → 3 → 2 there, so the PD clamp layer is not "
      "self-similar relative to the shell's own clamp boundary layer (width ~h), while at "
      "L/h = 10 δ < h throughout. (2) The interior. There PD is too stiff by an amount that "
      "does not depend on N: the least-squares factor PD/FEA over [0.1, 0.9]² at N = "
      f"{n1} is ux {s(r10, 'ux'):.3f}, uy {s(r10, 'uy'):.3f}, uz {s(r10, 'uz'):.3f}, rx "
      f"{s(r10, 'rx'):.3f}, ry {s(r10, 'ry'):.3f} (L/h = 10) and {s(r100, 'ux'):.3f}, "
      f"{s(r100, 'uy'):.3f}, {s(r100, 'uz'):.3f}, {s(r100, 'rx'):.3f}, {s(r100, 'ry'):.3f} "
      "(L/h = 100), and little is left after removing that one factor "
      f"({pct(rest_lo, 1)}–{pct(rest_hi, 1)} % at N = {n1}, except rz): the interior error is "
      "mostly a uniform change of stiffness, not a wrong shape. At low N the soft clamp "
      "partly cancels the stiff interior. As N grows the cancellation goes away, which is why "
      f"ux *rises* ({e(r10, 'ux', 0)} → {e(r10, 'ux', -1)} %) and uz at L/h = 100 is not "
      "monotone. uz at L/h = 10 falls because the clamp (shear-flexible at h = 0.1) "
      "dominates it at N = 50.")
    w("")
    w("**Why the interior error is N-independent.** With δ = mΔ and m fixed, every interior "
      "point has the same 28-neighbour family at every N, so the lattice-sum error of the "
      "energy (last section) is the same at every N. Refinement converges to the local "
      "continuum *of the lattice*, not to the isotropic shell. The numbers fit the measured "
      "energy ratios. At ν = 0.45, uniaxial strain gives W_pd/W_ccm = 1.0239 (C11 2.39 % too "
      "large) and biaxial strain 1.0099 (C11 + C12 0.99 % too large), so C12 is 2.1 % too "
      f"small. The lattice's in-plane Young's modulus is then {e_eff:.3f} E and its Poisson "
      f"ratio {nu_eff:.3f} instead of 0.45. In uniaxial stress that predicts PD/FEA = "
      f"{1 / e_eff:.3f} for ux and {nu_eff / 0.45 / e_eff:.3f} for uy; measured in the "
      f"interior: ux {s(r10, 'ux'):.3f} (the clamp restrains the lateral contraction, so the "
      f"plate is not in uniaxial stress everywhere) and uy {s(r10, 'uy'):.3f}. uy and rx (the "
      "anticlastic curvature, rx = ∂w/∂y) are lateral, Poisson-driven responses. Both scale "
      f"with the lattice's ν, which is {100 * (1 - nu_eff / 0.45):.1f} % low, and that is "
      "why they carry the largest errors. "
      "Bending has the same ratios (cylindrical 1.0239, spherical 1.0099), so uz and ry are "
      "too stiff in the interior too, by less: the soft clamp offsets part of it.")
    w("")
    w("**Drilling rotation rz.** rz is a penalty DOF in PD (its reaction on u, v is dropped, "
      "docs/model.md §4) and a finite-difference quantity in the FEA reference, which the FEA "
      "README trusts only away from the clamped corners, so large differences were "
      f"expected: {e(r10, 'rz', 0)} → {e(r10, 'rz', -1)} % overall. The rz table shows what "
      "they are made of. In the interior the rz DOF equals ½(∂uy/∂x − ∂ux/∂y) of PD's own "
      f"in-plane field to {pct(r10['cmp'][-1]['rz']['dof_vs_fd_inner'], 3)} % (L/h = 10) / "
      f"{pct(r100['cmp'][-1]['rz']['dof_vs_fd_inner'], 2)} % (L/h = 100) at N = {n1}, so the "
      "drilling equation does what it should there.")
    tol = tol_check
    if tol is not None and tol.get("ok"):
        w(f"The L/h = 100 figure is limited by the solver tolerance, not by the model: at "
          f"N = {tol['n']} the default tolerance leaves {pct(tol['default'], 3)} %, and the same "
          f"run at solver.tolerance = {tol['tol']:g} gives {pct(tol['dof_vs_fd_inner'], 3)} % "
          f"(the six L2 errors change by at most {100 * tol['err_change']:.3f} percentage "
          "points). rz, about 1e-8 rad there, is the DOF the relative force residual "
          "constrains least.")
    elif tol is not None:
        w(f"(The tighter-tolerance check run failed: {tol.get('why', '')}.)")
    w(f"The interior rz error ({reg(r10, inner, 'rz', -1)} %) is therefore the in-plane "
      f"field's: uy is {100 * (1 - s(r10, 'uy')):.0f} % low, and rz is the difference of two "
      "gradients of similar size. Near the boundaries the rz DOF departs from PD's own "
      f"rotation ({pct(r10['cmp'][0]['rz']['dof_vs_fd_all'], 0)} → "
      f"{pct(r10['cmp'][-1]['rz']['dof_vs_fd_all'], 0)} % overall for N = {n0} → {n1}): in "
      "the layers of width δ at the free and loaded edges and at the corners (see the rz error "
      "map), where the truncated families change the bond-rotation average that the drilling "
      "equation enforces. That part shrinks with N, which is why the overall rz error falls "
      "in both cases.")
    w("")
    w("**Free edges (surface effect).** pdshell has no surface correction, so points within δ "
      "of the free edges y = 0, W have truncated families. For ux, uy, uz, rx, ry the errors in "
      f"these layers are about the same as in the interior (N = {n1}, L/h = 10: uy "
      f"{reg(r10, free, 'uy', -1)} vs {reg(r10, inner, 'uy', -1)} %, rx "
      f"{reg(r10, free, 'rx', -1)} vs {reg(r10, inner, 'rx', -1)} %), and the error maps show no "
      "narrow band of width δ along y = 0, W for them: at this ν and loading the surface "
      "effect is small next to "
      f"the lattice error. rz is the exception (free-edge layers {reg(r10, free, 'rz', 0)} → "
      f"{reg(r10, free, 'rz', -1)} %). At the loaded edge the load p/Δ on one column of points "
      f"disturbs rx and rz locally (loaded-edge layer: rx {reg(r10, loaded, 'rx', -1)} %, "
      f"rz {reg(r10, loaded, 'rz', -1)} %), and ux "
      "shows a small kink in the last points of the profile.")
    w("")
    w("**Thin vs thick.** The membrane DOFs ux, uy give the same relative errors at "
      "L/h = 100 as at L/h = 10 (it is the same in-plane problem), and the bending DOFs "
      f"uz, rx, ry differ by at most {100 * thin_thick:.1f} percentage points at N = {n1}. "
      "That fits an error that is a property of the bond sums, "
      "not of h; only the clamp region differs (see above). Note the 0.2 % shear-factor "
      "difference (FEA ks = 1, PD ks = 5/6) in uz at L/h = 10; it is small next to the rest.")
    w("")
    w("**What would reduce the interior error.** Not refinement at fixed m, and not a "
      "scalar correction, which scales all bonds alike (next section). A larger m does not "
      "reliably help either: the square lattice's fourth bond moments, as fractions of the "
      "isotropic integrals (Σξc⁴, Σξc²s²; equal values would mean isotropy), are " +
      ", ".join(f"({a:.3f}, {b:.3f}) at m = {m:g}" for m, a, b in lattice_moments()) +
      ". They oscillate with m rather than converge. Direction-dependent bond weights, or "
      "partial-area quadrature that makes the bond sums isotropic, would.")
    w("")
    w(LATTICE_SECTION)
    # Sections written by hand (curved shells, corrections) live below MARKER and are kept.
    tail = ""
    if os.path.exists(md_path):
        with open(md_path, encoding="utf-8") as f:
            old = f.read()
        if MARKER in old:
            tail = old[old.index(MARKER):]
    with open(md_path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines).rstrip() + "\n\n" + (tail or MARKER + "\n"))


MARKER = "<!-- Sections below are maintained by hand; tools/verify_flat_shell.py keeps them. -->"


# Measured by the test suite (tests/test_model.cpp: HomogeneousEnergy, HomogeneousEnergyLattice,
# Dilatation); not recomputed by this script.
LATTICE_SECTION = """## Lattice anisotropy of the energy

Measured by the test suite (`tests/test_model.cpp`, tests `HomogeneousEnergy`,
`HomogeneousEnergyLattice`, `Dilatation`), not by this script: the PD energy density at an
interior point of a 21 × 21 plate, δ = 3.015Δx, no volume correction, for homogeneous fields,
divided by the classical (CCM) energy density:

| field | W_pd/W_ccm, ν = 0.45 | ν = 0.3 | ν = 0 |
|---|---|---|---|
| uniaxial εx | 1.0239 | 1.0410 | 1.0751 |
| biaxial εx = εy | 1.0099 | 1.0303 | 1.0895 |
| in-plane shear γxy | 0.9903 | 0.9903 | 0.9903 |
| cylindrical bending κx | 1.0239 | 1.0409 | 1.0750 |
| spherical bending κx = κy | 1.0099 | 1.0303 | 1.0895 |
| twist κxy | 0.9902 | 0.9902 | 0.9902 |
| transverse shear γxz, γyz | 1.0254 | 1.0254 | 1.0254 |
| uniaxial at 45° to the lattice | 1.0045 | 1.0163 | 1.0399 |

Pure shear with its principal axes along the lattice (45° to γxy; εx = −εy) gives 1.0607,
which equals the lattice's fourth bond moments: over the 28 neighbours,
Σξc⁴ = 1.037 and Σξc²s² = 0.990 of the isotropic integrals. The same deviatoric strain
carries 0.990 of the classical energy when its principal axes are at 45° to the lattice
(γxy) and 1.061 when they are along it: the square lattice at m = 3.015 is anisotropic by
about ±3.5 % in deviatoric energy. Bending repeats the in-plane numbers (the bending bond
sums have the same weights), and transverse shear is isotropic but 2.5 % stiff.

For ν < 1/3 the dilatation coefficient a1 = E h (3ν − 1)/(4(1 − ν²)) is negative, so for
fields with dilatation the bond term b Σξe² must supply more than the whole energy and the
dilatation term subtracts from it; the bond-sum error is then amplified, which is why the ratios grow as ν falls
(uniaxial 1.024 → 1.041 → 1.075 for ν = 0.45 → 0.3 → 0). A scalar correction (one factor on
all bonds, or a volume correction) cannot remove the anisotropy, since it scales the
along-lattice and diagonal moments alike; only direction-dependent bond weights could. The
dilatation from the lattice sums is θ ≈ 0.98 (ε_x + ε_y), as docs/model.md §3 says.

For the flat shell at ν = 0.45 these ratios mean an in-plane C11 2.4 % and C11 + C12 1.0 %
too large, i.e. an effective Young's modulus about 4.6 % too high and a Poisson ratio of about
0.43 instead of 0.45: that is the N-independent interior error of the verification above."""


# ----------------------------------------------------------------------------- main

TIGHT_TOL = 3e-10


def tolerance_check(args, results, sizes):
    """Rerun the thin case at a middle N with a tighter solver tolerance, to see whether the
    small drilling DOF is limited by the default tolerance."""
    case, res = results[1]
    k = len(sizes) // 2
    n = sizes[k]
    out = dict(n=n, tol=TIGHT_TOL, default=res["cmp"][k]["rz"]["dof_vs_fd_inner"])
    try:
        run = run_pd(args.pdshell, case, n, args.work, args.reuse,
                     extra=[f"solver.tolerance={TIGHT_TOL:g}"], tag="_tight")
    except Fail as e:
        out.update(ok=False, why=str(e).splitlines()[-1][:200])
        return out
    c = compare(run, res["fea"])
    out.update(ok=True, dof_vs_fd_inner=c["rz"]["dof_vs_fd_inner"],
               err_change=max(abs(c["err"][q] - res["cmp"][k]["err"][q]) for q in DOFS),
               iterations=run["summary"].get("iterations"))
    return out


def main(argv):
    p = argparse.ArgumentParser(description="Flat-shell verification report (seed §7.1).")
    p.add_argument("--pdshell", default=os.path.join(ROOT, "build", "app", "pdshell"))
    p.add_argument("--work", default="/tmp/pdshell_verify", help="PD outputs (outside the repo)")
    p.add_argument("--sizes", default="50,100,150")
    p.add_argument("--reuse", action="store_true",
                   help="reuse existing PD outputs in --work (they may be from an older binary)")
    p.add_argument("--md", default=os.path.join(ROOT, "docs", "verification.md"))
    p.add_argument("--img", default=os.path.join(ROOT, "docs", "img"))
    args = p.parse_args(argv)
    t0 = time.monotonic()
    try:
        sizes = [int(v) for v in args.sizes.split(",") if v.strip()]
        if not sizes or min(sizes) < 10:
            raise Fail(f"--sizes {args.sizes!r}: give resolutions ≥ 10")
        if not os.access(args.pdshell, os.X_OK):
            raise Fail(f"{args.pdshell}: not an executable (build with cmake --build build)")
        os.makedirs(args.work, exist_ok=True)
        os.makedirs(args.img, exist_ok=True)
        # Run a private copy: the build tree may be rebuilt while the script runs.
        # With --reuse the earlier copy stays, so the outputs and the recorded hash match.
        snapshot = os.path.join(args.work, "pdshell")
        if not (args.reuse and os.path.exists(snapshot)):
            shutil.copy2(args.pdshell, snapshot)
        args.pdshell = snapshot
        binid = binary_id(snapshot)
        results, interp_err = [], {}
        for case in CASES:
            fea = Grid(read_csv(os.path.join(ROOT, case["ref"])), case["ref"])
            interp_err[case["key"]] = interpolation_error(fea)
            runs = [run_pd(args.pdshell, case, n, args.work, args.reuse) for n in sizes]
            cmp = [compare(r, fea) for r in runs]
            pts = {"(L, W/2)": [pointwise(r, fea, L, W / 2) for r in runs],
                   "(3L/4, W/2)": [pointwise(r, fea, 0.75 * L, W / 2) for r in runs]}
            res = dict(runs=runs, cmp=cmp, pts=pts, fea=fea)
            results.append((case, res))
            k = case["key"]
            plot_profiles(runs, fea, "y", W / 2, ["ux", "uz", "ry"], case["title"],
                          os.path.join(args.img, f"verify_{k}_y05.png"))
            plot_profiles(runs, fea, "x", L / 2, ["uy", "rx", "rz"], case["title"],
                          os.path.join(args.img, f"verify_{k}_x05.png"))
            plot_uz_maps(runs[-1], fea, case["title"],
                         os.path.join(args.img, f"verify_{k}_uz_map.png"))
            plot_error_maps(runs[-1], fea, case["key"],
                            os.path.join(args.img, f"verify_{k}_error_maps.png"))
        plot_convergence(results, os.path.join(args.img, "verify_convergence.png"))
        tol_check = tolerance_check(args, results, sizes)
        write_report(args.md, args.img, results, interp_err, sizes, time.monotonic() - t0,
                     binid, tol_check)
    except Fail as e:
        print(f"verify_flat_shell: {e}", file=sys.stderr)
        return 2
    print(f"verify_flat_shell: wrote {args.md} and images in {args.img} "
          f"({time.monotonic() - t0:.0f} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
