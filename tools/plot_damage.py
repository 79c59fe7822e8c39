#!/usr/bin/python3
"""Damage maps of quasi-static snapshots, the seed's way: local damage φ in [0, RANGE].

usage: plot_damage.py OUTDIR [--title T] [--range 0.37] SNAP.csv=TIME [SNAP.csv=TIME ...]

Each SNAP.csv is a pdshell points.csv (x, y, z, ..., damage). Writes OUTDIR/damage_t<TIME>.png
per snapshot and OUTDIR/damage_maps.png with all of them side by side. Each point is drawn as a
square of its spacing, so a crack shows as a line of damaged cells. Exits 0 with a note when
matplotlib is missing; 2 on bad input.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_fields import InputError, in_plane_axes, read_csv, save_atomic  # noqa: E402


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
    sc = ax.scatter(px[order], py[order], c=phi[order], s=s, marker="s", cmap="jet", vmin=0.0,
                    vmax=vmax, linewidths=0)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{a} [m]")
    if ylabel:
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
