#!/usr/bin/python3
"""A run's curves: load–displacement of a quasi-static run, energies of an explicit one.

usage: plot_history.py OUTDIR [--history HISTORY_CSV] [--energy ENERGY_CSV] [--title T]
                       [--banner TEXT]

--history (a pdshell history.csv: step,time,factor,broken_bonds,...,reaction_x..z,...,
equilibrium) writes OUTDIR/load_displacement.png: the load (|reaction| at the driven DOFs under
displacement control, else |applied force|) against the history factor (the driven displacement
under displacement control), and the broken bonds against the factor. Steps without equilibrium
are marked; a history that ends without equilibrium gets a red banner, as does --banner TEXT.
--energy (an energy.csv: step,time,kinetic,strain,contact,external_work,total) writes
OUTDIR/energy.png. Exits 0 with a note when matplotlib is missing; 2 on bad input.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_fields import InputError, read_csv, save_atomic  # noqa: E402

HISTORY_COLUMNS = ["factor", "broken_bonds", "applied_x", "applied_y", "applied_z",
                   "reaction_x", "reaction_y", "reaction_z", "equilibrium"]
ENERGY_COLUMNS = ["time", "kinetic", "strain", "external_work", "total"]


def need(cols, names, path):
    missing = [c for c in names if c not in cols]
    if missing:
        raise InputError(f"{path}: missing columns: {', '.join(missing)}")
    if cols[names[0]].size == 0:
        raise InputError(f"{path}: no data rows")


def banner(fig, lines):
    import textwrap

    for i, line in enumerate(lines):
        fig.text(0.5, 0.985 - 0.045 * i, textwrap.shorten(line, 140), ha="center", va="top",
                 fontsize=8.5, color="white", fontweight="bold",
                 bbox=dict(facecolor="#b00000", edgecolor="none", pad=2.5))


def plot_history(plt, cols, title, extra, out):
    import numpy as np

    f = cols["factor"]
    react = np.sqrt(cols["reaction_x"] ** 2 + cols["reaction_y"] ** 2 + cols["reaction_z"] ** 2)
    appl = np.sqrt(cols["applied_x"] ** 2 + cols["applied_y"] ** 2 + cols["applied_z"] ** 2)
    eq = cols["equilibrium"] != 0
    use_reaction = bool(np.any(np.isfinite(react) & (react > 0)))
    load = react if use_reaction else appl
    lines = list(extra)
    if not eq[-1]:
        lines.append(f"the history stopped without equilibrium at step "
                     f"{int(cols['step'][-1]) if 'step' in cols else len(f)} "
                     f"(factor {f[-1]:.4g})")
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7.0, 6.4 + 0.3 * len(lines)), sharex=True,
                                 gridspec_kw=dict(height_ratios=[3, 2]))
    a1.plot(f[eq], load[eq], "o-", ms=3, lw=1.2, color="#1f4e9c",
            label="|reaction| at the driven DOFs" if use_reaction else "|applied force|")
    if not eq.all():
        a1.plot(f[~eq], np.where(np.isfinite(load[~eq]), load[~eq], 0.0), "x", color="#b00000",
                ms=7, mew=2, label="no equilibrium")
    a1.set_ylabel("load [N]")
    a1.grid(alpha=0.3)
    a1.legend(fontsize=8, loc="best")
    a2.plot(f, cols["broken_bonds"], "-", color="#444444", lw=1.4)
    a2.set_ylabel("broken bonds")
    a2.set_xlabel("load factor (driven displacement [m] under displacement control)"
                  if use_reaction else "load factor (force scale under force control)")
    a2.grid(alpha=0.3)
    if "crack_extension" in cols:
        ce = cols["crack_extension"]
        if np.any(np.isfinite(ce) & (ce > 0)):
            a3 = a2.twinx()
            a3.plot(f, ce, "--", color="#c05000", lw=1.2)
            a3.set_ylabel("crack extension [m]", color="#c05000")
            a3.tick_params(axis="y", colors="#c05000")
    head = f"{title}: " if title else ""
    top = 1.0 - (0.055 * len(lines) + 0.02) if lines else 0.98
    fig.suptitle(f"{head}load–displacement ({len(f)} steps, peak load {np.nanmax(load):.4g} N)"
                 if np.any(np.isfinite(load)) else f"{head}load–displacement", fontsize=11,
                 y=top)
    fig.tight_layout(rect=(0, 0, 1, top - 0.03))
    banner(fig, lines)
    save_atomic(fig, out, dpi=110)
    plt.close(fig)


def plot_energy(plt, cols, title, extra, out):
    import numpy as np

    t = cols["time"]
    scale, unit = (1e6, "μs") if np.nanmax(np.abs(t)) < 1e-3 else (1.0, "s")
    lines = list(extra)
    fig, ax = plt.subplots(figsize=(7.0, 4.6 + 0.3 * len(lines)))
    for name, colour, style in (("kinetic", "#1f4e9c", "-"), ("strain", "#2e8b3a", "-"),
                                ("contact", "#8e44ad", "-"), ("external_work", "#c05000", "--"),
                                ("total", "#111111", "-")):
        if name in cols and (name != "contact" or np.any(cols[name] != 0)):
            ax.plot(t * scale, cols[name], style, color=colour, lw=2.0 if name == "total" else 1.3,
                    label=name.replace("_", " "))
    ax.set_xlabel(f"time [{unit}]")
    ax.set_ylabel("energy [J]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    tot, work = cols["total"], cols["external_work"]
    ref = max(float(np.nanmax(np.abs(cols["kinetic"]))), float(np.nanmax(np.abs(work))),
              float(np.nanmax(np.abs(cols["strain"]))), 1e-300)
    drift = float(np.nanmax(np.abs(tot - work - (tot[0] - work[0]))) / ref)
    head = f"{title}: " if title else ""
    top = 1.0 - (0.07 * len(lines) + 0.02) if lines else 0.98
    fig.suptitle(f"{head}energies (balance: |total − work − initial| ≤ {drift:.2%} of the "
                 "largest)", fontsize=10.5, y=top)
    fig.tight_layout(rect=(0, 0, 1, top - 0.03))
    banner(fig, lines)
    save_atomic(fig, out, dpi=110)
    plt.close(fig)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("outdir")
    p.add_argument("--history", default="", help="a quasi-static run's history.csv")
    p.add_argument("--energy", default="", help="an explicit run's energy.csv")
    p.add_argument("--title", default="")
    p.add_argument("--banner", default="", help="a failure note drawn on every plot")
    args = p.parse_args(argv)
    if not args.history and not args.energy:
        print("plot_history: nothing to plot (give --history or --energy)", file=sys.stderr)
        return 2
    try:
        import matplotlib
        import numpy as np  # noqa: F401
    except ImportError as e:
        print(f"plot_history: {e.name or 'matplotlib'} not installed; no plots written",
              file=sys.stderr)
        return 0
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    extra = [args.banner] if args.banner else []
    try:
        jobs = []
        if args.history:
            cols = read_csv(args.history)
            need(cols, HISTORY_COLUMNS, args.history)
            jobs.append((plot_history, cols, "load_displacement.png"))
        if args.energy:
            cols = read_csv(args.energy)
            need(cols, ENERGY_COLUMNS, args.energy)
            jobs.append((plot_energy, cols, "energy.png"))
    except InputError as e:
        print(f"plot_history: {e}", file=sys.stderr)
        return 2
    try:
        os.makedirs(args.outdir, exist_ok=True)
        for fn, cols, name in jobs:
            fn(plt, cols, args.title, extra, os.path.join(args.outdir, name))
    except OSError as e:
        print(f"plot_history: {args.outdir}: cannot write: {e.strerror}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
