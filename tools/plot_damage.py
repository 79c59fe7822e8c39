#!/usr/bin/python3
"""Damage maps of quasi-static snapshots, the seed's way: local damage φ in [0, RANGE].

usage: plot_damage.py OUTDIR [--title T] [--range 0.37] SNAP.csv=TIME [SNAP.csv=TIME ...]

Each SNAP.csv is a pdshell points.csv (x, y, z, ..., damage). Writes OUTDIR/damage_t<TIME>.png
per snapshot and OUTDIR/damage_maps.png with all of them side by side. Each point is drawn as a
square of its spacing, so a crack shows as a line of damaged cells. A curved shell (its thinnest
extent over 10% of its largest: a cup, an egg) is drawn in two orthographic views, a side view
from −y and a bottom view from −z, each painted far to near so that the near side hides the far
side. Exits 0 with a note when matplotlib is missing; 2 on bad input.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_fields import DAMAGE_CMAP, InputError, in_plane_axes, read_csv, save_atomic  # noqa: E402


def draw(ax, cols, vmax, ylabel=True):
    import numpy as np

    a, b = in_plane_axes(cols)
    px, py, phi = cols[a], cols[b], np.clip(cols["damage"], 0.0, vmax)
    order = np.argsort(phi)  # damaged points on top
    width = float(px.max() - px.min()) or 1.0
    # Marker size: one spacing, estimated from the point density.
    spacing = np.sqrt(width * (float(py.max() - py.min()) or width) / max(px.size, 1))
    fig_w = ax.get_window_extent().width / ax.figure.dpi * 72.0
    s = (spacing / width * fig_w) ** 2
    sc = ax.scatter(px[order], py[order], c=phi[order], s=s, marker="s", cmap=DAMAGE_CMAP, vmin=0.0,
                    vmax=vmax, linewidths=0)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{a} [m]")
    if ylabel:
        ax.set_ylabel(f"{b} [m]")
    return sc


def is_curved(cols):
    import numpy as np

    ext = sorted(float(np.ptp(cols[a])) for a in ("x", "y", "z"))
    return ext[2] > 0 and ext[0] > 0.1 * ext[2]


def draw_view(ax, cols, vmax, a, b, depth):
    """Orthographic view onto axes (a, b), the viewer at depth −∞ (painter's order)."""
    import numpy as np

    px, py, d = cols[a], cols[b], cols[depth]
    phi = np.clip(cols["damage"], 0.0, vmax)
    pts = np.stack([cols["x"], cols["y"], cols["z"]], axis=1)
    rng = np.random.default_rng(0)
    sample = pts[rng.choice(len(pts), size=min(400, len(pts)), replace=False)]
    dist = np.sqrt(((sample[:, None, :] - pts[None, :, :]) ** 2).sum(axis=2))
    dist[dist == 0.0] = np.inf
    spacing = float(np.median(dist.min(axis=1)))
    order = np.argsort(-d)  # far first
    width = float(max(np.ptp(px), np.ptp(py))) or 1.0
    fig_w = ax.get_window_extent().width / ax.figure.dpi * 72.0
    s = (1.6 * spacing / width * fig_w) ** 2
    sc = ax.scatter(px[order], py[order], c=phi[order], s=s, marker="s", cmap=DAMAGE_CMAP, vmin=0.0,
                    vmax=vmax, linewidths=0)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{a} [m]")
    ax.set_ylabel(f"{b} [m]")
    return sc


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("outdir")
    ap.add_argument("snapshots", nargs="+", help="points CSV=time")
    ap.add_argument("--title", default="")
    ap.add_argument("--range", type=float, default=0.37)
    args = ap.parse_args()
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("damage maps skipped: matplotlib not installed (apt-get install python3-matplotlib)")
        return 0
    try:
        snaps = []
        for item in args.snapshots:
            path, sep, t = item.rpartition("=")
            if not sep:
                raise InputError(f"{item}: expected CSV=TIME")
            cols = read_csv(path)
            if "damage" not in cols:
                raise InputError(f"{path}: no damage column")
            snaps.append((float(t), cols))
    except (InputError, ValueError) as e:
        print(f"plot_damage: {e}", file=sys.stderr)
        return 2
    os.makedirs(args.outdir, exist_ok=True)
    if snaps and is_curved(snaps[0][1]):
        views = [("side view (from -y)", "x", "z", "y"), ("bottom view (from -z)", "x", "y", "z")]
        for t, cols in snaps:
            fig, axes = plt.subplots(1, 2, figsize=(10.0, 5.0))
            for ax, (name, a, b, d) in zip(axes, views):
                sc = draw_view(ax, cols, args.range, a, b, d)
                ax.set_title(name)
            fig.colorbar(sc, ax=list(axes), label="damage φ", shrink=0.8)
            fig.suptitle(f"{args.title}  t = {t:.6g} s")
            save_atomic(fig, os.path.join(args.outdir, f"damage_t{t:.6g}.png"))
            plt.close(fig)
        n = len(snaps)
        fig, axes = plt.subplots(2, n, figsize=(3.2 * n + 1.0, 6.5), squeeze=False)
        for i, (t, cols) in enumerate(snaps):
            for r, (name, a, b, d) in enumerate(views):
                sc = draw_view(axes[r][i], cols, args.range, a, b, d)
                axes[r][i].set_title(f"t = {t:.6g} s" if r == 0 else name.split(" (")[0])
        fig.colorbar(sc, ax=[ax for row in axes for ax in row], label="damage φ", shrink=0.8)
        if args.title:
            fig.suptitle(args.title)
        save_atomic(fig, os.path.join(args.outdir, "damage_maps.png"))
        plt.close(fig)
        return 0
    for t, cols in snaps:
        fig, ax = plt.subplots(figsize=(5.0, 6.0))
        sc = draw(ax, cols, args.range)
        fig.colorbar(sc, ax=ax, label="damage φ")
        ax.set_title(f"{args.title}  t = {t:.6g}")
        fig.tight_layout()
        save_atomic(fig, os.path.join(args.outdir, f"damage_t{t:.6g}.png"))
        plt.close(fig)
    n = len(snaps)
    fig, axes = plt.subplots(1, n, figsize=(3.2 * n + 1.0, 4.0), squeeze=False, sharey=True)
    for i, (ax, (t, cols)) in enumerate(zip(axes[0], snaps)):
        sc = draw(ax, cols, args.range, ylabel=(i == 0))
        ax.set_title(f"t = {t:.6g}")
    fig.colorbar(sc, ax=list(axes[0]), label="damage φ", shrink=0.8)
    if args.title:
        fig.suptitle(args.title)
    save_atomic(fig, os.path.join(args.outdir, "damage_maps.png"))
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
