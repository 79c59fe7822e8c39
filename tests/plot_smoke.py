#!/usr/bin/python3
"""Plot smoke test: coarse runs with plots on, and checks that the PNGs are there and not blank.

usage: plot_smoke.py PDSHELL [WORKDIR]

Runs a coarse T-joint (two flat parts, implicit), a coarse glass cup (a surface of revolution,
explicit) and a coarse Griffith plate (quasi-static, cracking) with output.plots on; checks that
every expected PNG exists, is larger than a few KB and has more than a few distinct colours; that
each part is drawn in its own surface coordinates (the web in x–z, the cup unrolled); that the
signed colour scale is symmetric with 0 in a neutral middle bin; and that a --banner shows.
Exits 77 (skipped) when /usr/bin/python3 has no matplotlib.
"""

import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tools"))

FIELDS = ["ux", "uy", "uz", "rx", "ry", "rz", "u_mag"]
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(pdshell, case, out, sets):
    cmd = [pdshell, "run", os.path.join(ROOT, case), "-o", out, "--set", "output.plots=true"]
    cmd += sets
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    check(p.returncode == 0, f"pdshell run {case} (exit {p.returncode})")
    if p.returncode != 0:
        print(p.stdout[-3000:])
    check("plots failed" not in p.stdout and "plots skipped" not in p.stdout,
          f"{case}: no plot failure note")
    return p.stdout


def colours(path):
    import numpy as np
    import matplotlib.image as mimg

    img = mimg.imread(path)
    rgb = np.round(img[..., :3] * 255).astype(np.int32).reshape(-1, 3)
    return rgb, len(np.unique(rgb[:, 0] * 65536 + rgb[:, 1] * 256 + rgb[:, 2]))


def check_png(path, min_kb=15, min_colours=12):
    name = os.path.relpath(path, os.path.dirname(os.path.dirname(path)))
    if not os.path.isfile(path):
        check(False, f"{name} exists")
        return None
    kb = os.path.getsize(path) / 1024
    rgb, n = colours(path)
    check(kb > min_kb, f"{name}: {kb:.0f} KB > {min_kb} KB")
    check(n > min_colours, f"{name}: {n} distinct colours > {min_colours}")
    # Not only axes and text: colours that are not grey (the map's bins, the curves).
    import numpy as np

    vivid = rgb[rgb.max(axis=1) - rgb.min(axis=1) > 40]
    nv = len(np.unique(vivid[:, 0] * 65536 + vivid[:, 1] * 256 + vivid[:, 2]))
    check(nv >= 3, f"{name}: {nv} distinct non-grey colours >= 3")
    return rgb


def main(argv):
    if len(argv) < 1:
        print(__doc__)
        return 2
    try:
        import matplotlib  # noqa: F401
        import numpy as np
    except ImportError:
        print("plot_smoke: skipped: /usr/bin/python3 has no matplotlib")
        return 77
    import plot_fields as pf

    pdshell = argv[0]
    work = argv[1] if len(argv) > 1 else tempfile.mkdtemp(prefix="pdshell_plot_smoke_")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    # A T-joint: two flat parts, the web standing in the x–z plane.
    tj = os.path.join(work, "t_joint")
    run(pdshell, "examples/03b_t_joint/case.yaml", tj,
        ["parts.0.geometry.nx=25", "parts.0.geometry.ny=11", "parts.1.geometry.nx=25",
         "parts.1.geometry.ny=5"])
    for f in FIELDS:
        check_png(os.path.join(tj, f + ".png"))
    check(not [f for f in os.listdir(tj) if f.endswith(".log")], "t_joint: no plot logs left")
    cols = pf.read_csv(os.path.join(tj, "points.csv"))
    xyz = np.stack([cols["x"], cols["y"], cols["z"]], axis=1)
    parts = sorted(set(cols["part"].astype(int)))
    check(parts == [0, 1], f"t_joint: parts {parts}")
    notes = [pf.surface_param(xyz[cols["part"] == k]).note for k in parts]
    check(notes == ["plane xy", "plane xz"], f"t_joint: flange and web in their planes {notes}")

    # A banner (the run's stop reason, from pdshell) is drawn in red.
    ban = os.path.join(work, "banner")
    p = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "plot_fields.py"),
                        os.path.join(tj, "points.csv"), ban, "--title=t",
                        "--banner=stopped at step 3: come apart"], capture_output=True, text=True)
    check(p.returncode == 0, "plot_fields.py --banner")
    rgb = check_png(os.path.join(ban, "uz.png"))
    if rgb is not None:
        red = np.sum((rgb[:, 0] == 176) & (rgb[:, 1] == 0) & (rgb[:, 2] == 0))
        check(red > 500, f"banner: {red} red pixels")

    # A glass cup: one part, a surface of revolution, unrolled; explicit: energy.png.
    cup = os.path.join(work, "cup")
    run(pdshell, "examples/06_glass_cup/case.yaml", cup,
        ["shell.geometry.n_phi=48", "shell.geometry.n_t=12", "solver.end_time=2e-7",
         "solver.output_every.time=1e-7", "output.snapshots=[2e-7]"])
    for f in FIELDS + ["energy", "damage_maps"]:
        check_png(os.path.join(cup, f + ".png"))
    cols = pf.read_csv(os.path.join(cup, "points.csv"))
    par = pf.surface_param(np.stack([cols["x"], cols["y"], cols["z"]], axis=1))
    check(par.kind == "revolution" and par.note.endswith("about z"), f"cup: {par.note}")
    check(par.u.max() - par.u.min() > 340, "cup: unrolled over the whole circle")

    # A cracking plate, quasi-static: load_displacement.png and damage.png.
    gr = os.path.join(work, "griffith")
    run(pdshell, "tests/data/griffith.yaml", gr,
        ["shell.geometry.nx=16", "shell.geometry.ny=24", "solver.steps=12"])
    for f in FIELDS + ["damage", "load_displacement"]:
        check_png(os.path.join(gr, f + ".png"))

    # A history that ended without equilibrium (the specimen came apart) gets a red banner.
    if os.path.isfile(os.path.join(gr, "history.csv")):
        with open(os.path.join(gr, "history.csv")) as f:
            lines = f.read().splitlines()
        head = lines[0].split(",")
        last = lines[-1].split(",")
        last[head.index("equilibrium")] = "0"
        for k in ("reaction_x", "reaction_y", "reaction_z"):
            last[head.index(k)] = "nan"
        failed = os.path.join(work, "failed")
        os.makedirs(failed)
        with open(os.path.join(failed, "history.csv"), "w") as f:
            f.write("\n".join(lines[:-1] + [",".join(last)]) + "\n")
        p = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "plot_history.py"), failed,
                            "--history=" + os.path.join(failed, "history.csv")],
                           capture_output=True, text=True)
        check(p.returncode == 0, f"plot_history.py on a failed history {p.stderr.strip()}")
        rgb = check_png(os.path.join(failed, "load_displacement.png"))
        if rgb is not None:
            red = np.sum((rgb[:, 0] == 176) & (rgb[:, 1] == 0) & (rgb[:, 2] == 0))
            check(red > 500, f"failed history: {red} red banner pixels")

    # Signed scales: symmetric, 0 in the middle of the (neutral) middle bin, no step at 0.
    for amax in (1.0, 3.7e-5, 0.2914, 7e-17):
        levels, step = pf.signed_levels(amax)
        mid = len(levels) // 2
        check(np.allclose(levels, -levels[::-1]) and levels[-1] >= amax
              and abs(levels[mid - 1] + levels[mid]) < 1e-12 * amax, f"signed levels {amax:g}")
    sc = pf.colour_scale("rz", np.array([-2e-6, -1e-12, 0.0, 1e-12, 4.5e-6]))
    bins = sc["norm"](np.array([-1e-12, 0.0, 1e-12]))
    check(len(set(int(b) for b in bins)) == 1, "values around 0 share one bin")
    centre = sc["cmap"](int(bins[0]))
    rounded = tuple(round(c, 2) for c in centre[:3])
    check(min(centre[:3]) > 0.9, f"the bin around 0 is neutral {rounded}")

    if failures:
        print(f"plot_smoke: {len(failures)} checks failed (outputs in {work})")
        return 1
    if len(argv) < 2:
        shutil.rmtree(work, ignore_errors=True)
    print("plot_smoke: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
