#!/usr/bin/env python3
"""Performance table of docs/performance.md (run through tools/bench.sh).

Runs, in one go: the STREAM-style triad (build/bench/pdshell_stream), the force-kernel
benchmark on a flat plate and on a cylindrical panel (build/bench/pdshell_bench, one process
per geometry so that its resident memory is its own), and optionally LAMMPS pair_style
peri/lps on a simple-cubic lattice. Prints one Markdown table and the machine's load.

With --all it then runs the solver rows of the speed issue's table in the same go, through
tools/scaling.py and tools/accuracy.py, and prints every row side by side with its target
(docs/performance.md, "Current figures against the targets"): the explicit step, set-up and
memory at PDSHELL_BENCH_N^2 points; the static solve at 150^2, its wall time against N (150^2,
300^2, 600^2); time to accuracy on §7.1 (N = 75, 100); the quasi-static load step against N
(40 x 60, 80 x 120); and, where build/app/pdshell_mpi exists, the implicit iterations on 1, 2,
4 and 8 processes (multigrid and factor, §7.1 at 100^2). --million adds the 10^6-point static
solve (pdshell_mpi, 2 processes, multigrid: about 5 minutes and 18 GB here).

Environment: PDSHELL_BENCH_N (points per side, default 1000 = 10^6 points), LAMMPS_L (lattice
cells per side, default 40), LAMMPS_STEPS (default 10), PDSHELL_BENCH_STATIC (with --all: the
static sizes, default "150 300 600"; the first is the 150^2 row, the next two the 300^2 / 600^2
row).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.join(ROOT, "build", "bench")


def load():
    with open("/proc/loadavg") as f:
        return f.read().split()[0]


def env_threads(n):
    e = dict(os.environ)
    e["OMP_NUM_THREADS"] = str(n)
    e.setdefault("OMP_WAIT_POLICY", "passive")
    return e


def stream(threads):
    out = subprocess.run([os.path.join(BUILD, "pdshell_stream")] + [str(t) for t in threads],
                         env=env_threads(max(threads)), capture_output=True, text=True, check=True)
    bw = {}
    for line in out.stdout.splitlines():
        t, gbs, _ = line.split()
        bw[int(t)] = float(gbs) * 1e9
    return bw


def kernel(geometry, min_time):
    out = subprocess.run([os.path.join(BUILD, "pdshell_bench"), f"--benchmark_filter=BM_{geometry}/",
                          "--benchmark_format=json", f"--benchmark_min_time={min_time}"],
                         env=env_threads(2), capture_output=True, text=True, check=True)
    rows = {}
    for b in json.loads(out.stdout)["benchmarks"]:
        threads = int(b["name"].split("/")[1])
        rows[threads] = b
    return rows


# sc lattice, horizon 3.015 spacings: the number of partners of every atom of a periodic box.
def lattice_partners(r=3.015):
    m = int(r) + 1
    return sum(1 for i in range(-m, m + 1) for j in range(-m, m + 1) for k in range(-m, m + 1)
               if (i, j, k) != (0, 0, 0) and (i * i + j * j + k * k) <= r * r)


def lammps(cells, steps, install):
    lmp = shutil.which("lmp")
    if lmp is None and install:
        sudo = [] if os.geteuid() == 0 else ["sudo"]
        r = subprocess.run(sudo + ["apt-get", "install", "-y", "-qq", "lammps"],
                           env=dict(os.environ, DEBIAN_FRONTEND="noninteractive"),
                           capture_output=True, text=True)
        if r.returncode != 0:
            return None, "apt-get install lammps failed (offline?): " + r.stderr.strip()[-200:]
        lmp = shutil.which("lmp")
    if lmp is None:
        return None, "lmp not installed (run with --lammps to install Debian's lammps)"
    with tempfile.TemporaryDirectory() as d:
        out = subprocess.run([lmp, "-in", os.path.join(ROOT, "bench", "lammps", "in.lps"),
                              "-var", "L", str(cells), "-var", "steps", str(steps), "-log", "none"],
                             cwd=d, env=env_threads(1), capture_output=True, text=True, check=True)
    text = out.stdout
    # The second "Loop time" block is the timed run (the first is run 0: setup only).
    blocks = text.split("Loop time of")
    last = blocks[-1]
    atoms = int(re.search(r"for \d+ steps with (\d+) atoms", last).group(1))
    pair = float(re.search(r"^Pair\s*\|\s*([0-9.eE+-]+)", last, re.M).group(1))
    bonds = atoms * lattice_partners()
    return {"atoms": atoms, "bonds": bonds, "steps": steps, "pair_s": pair,
            "rate": bonds * steps / pair, "version": text.splitlines()[0].strip()}, None


def solver_rows(n, res, bw, lmp, million):
    """The whole table of the speed issue, kernel rows from this run's res, the rest measured now."""
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import scaling as S  # noqa: E402
    import accuracy as A  # noqa: E402
    rows = []
    pl, pa = res["Plate"], res["Panel"]
    per_core = lmp["rate"] if lmp else None
    vs = (lambda r: f" ({r / per_core:.1f}× LAMMPS per core)") if per_core else (lambda r: "")
    rows.append(("STREAM triad", f"{bw[1] / 1e9:.1f} GB/s (1 thread), {bw[2] / 1e9:.1f} GB/s (2)", "–"))
    rows.append((f"force kernel, flat plate {n}² points",
                 f"{pl[1]['bond_evals/s'] / 1e6:.0f} M bond evals/s (1 thread){vs(pl[1]['bond_evals/s'])}, "
                 f"{pl[2]['bond_evals/s'] / 1e6:.0f} M (2); {pl[1]['stream_B/bond']:.0f} B/bond streamed, "
                 f"{pl[1]['bond_evals/s'] * pl[1]['stream_B/bond'] / bw[1]:.0%} of its memory bound",
                 "≥ 330 M per thread (≥ 20× LAMMPS per core)"))
    rows.append((f"force kernel, cylindrical panel {n}² points",
                 f"{pa[1]['bond_evals/s'] / 1e6:.0f} M (1){vs(pa[1]['bond_evals/s'])}, "
                 f"{pa[2]['bond_evals/s'] / 1e6:.0f} M (2); {pa[1]['stream_B/bond']:.0f} B/bond streamed, "
                 f"{pa[1]['bond_evals/s'] * pa[1]['stream_B/bond'] / bw[1]:.0%} of its memory bound",
                 "≥ 250 M per thread (≥ 15× LAMMPS), ≤ 60 B/bond streamed"))
    rows.append(("LAMMPS peri/lps, same run",
                 f"{lmp['rate'] / 1e6:.1f} M bond evals/s per core" if lmp else "not run (--lammps)",
                 "(anchor)"))
    with tempfile.TemporaryDirectory() as d:
        (_, pts, step, setup, rss, ld), = S.explicit([n], 2, d, 15.0)
        bonds = pl[2]["bonds"]
        rows.append((f"explicit step, {n}² points, 2 threads",
                     f"{step * 1e3:.0f} ms; set-up {setup:.1f} s; {rss / 1e9:.2f} GB "
                     f"(≈ {rss / pts / 1e3:.1f} kB per point, {rss / bonds:.0f} B per bond); load {ld}",
                     "≤ 50 ms; set-up ≤ 3 s; ≤ 60 B per bond"))
        sizes = [int(v) for v in os.environ.get("PDSHELL_BENCH_STATIC", "150 300 600").split()]
        st = S.static(sizes, 2, d)
        m = re.search(r"(\d+) GMRES it\. to \S+ in ([0-9.]+) s", st[0][4])
        rows.append((f"static §7.1 {sizes[0]}²", f"{m.group(2)} s solve ({m.group(1)} GMRES its.), "
                     f"{st[0][2]:.2f} s wall" if m else f"{st[0][2]:.2f} s wall", "≤ 0.5 s"))
        case = next(c for c in A.CASES if c["key"] == "flat L/h=10")
        ref = A.read(os.path.join(ROOT, "tests", "reference", case["ref"]))
        sets = dict((t, f) for t, _, f in A.FORMULATIONS)["corrected"](case)
        acc = []
        for k in (75, 100):
            pts_k, wall = A.run(os.path.join(ROOT, "build", "app", "pdshell"), case,
                                sets + [f"{case['n'][0]}={k}", f"{case['n'][1]}={k}"], d, f"acc{k}")
            acc.append(f"{A.worst(A.errors(pts_k, ref, case['kind'])):.2f} % at {k}² in {wall:.2f} s")
        rows.append(("time to accuracy, §7.1 (worst judged component against the converged S8R)",
                     "; ".join(acc), "≤ 1 % in ≤ 2 s"))
        big = ""
        if million:
            S_extra = ["solver.gmres_restart=30"]
            (_, _, w, r, sv, _), = S.static([1000], 1, d, 2, "multigrid", extra=S_extra)
            big = f"; 10⁶ points, pdshell_mpi 2 processes, multigrid: {w:.0f} s wall, {r / 1e9:.1f} GB " \
                  f"per process ({sv})"
        rows.append((f"static {sizes[1]}² / {sizes[2]}²",
                     f"{st[1][2]:.1f} s, {st[1][3] / 1e9:.2f} GB / {st[2][2]:.1f} s, {st[2][3] / 1e9:.2f} GB "
                     f"(wall ∝ N^{S.fit_exponent([r[1] for r in st], [r[2] for r in st]):.2f} over "
                     f"{sizes[0]}²–{sizes[-1]}²){big}", "10⁶ points ≤ 60 s within 8 GB; wall ∝ N^≤1.1"))
        qs = S.quasi_static([40, 80], 2, d)
        rows.append(("quasi-static load step",
                     f"∝ N^{S.fit_exponent([r[1] for r in qs], [r[2] for r in qs]):.2f} "
                     f"({qs[0][2] * 1e3:.0f} ms at {qs[0][1]} points, {qs[1][2] * 1e3:.0f} ms at "
                     f"{qs[1][1]})", "∝ N^≤1.2"))
        if os.path.exists(S.PDSHELL_MPI):
            its = {}
            for pc in ("multigrid", "factor"):
                cells = []
                for np_ in (1, 2, 4, 8):
                    if pc == "factor" and np_ == 1:
                        (_, _, _, _, sv, _), = S.static([100], 1, d)
                    else:
                        (_, _, _, _, sv, _), = S.static([100], 1, d, np_, pc)
                    m = re.search(r"(\d+) GMRES it\.", sv)
                    cells.append(m.group(1) if m else "–")
                its[pc] = " / ".join(cells)
            rows.append(("implicit on 1 / 2 / 4 / 8 processes (§7.1 100², GMRES iterations)",
                         f"multigrid {its['multigrid']}; factor (Schwarz) {its['factor']}",
                         "iterations flat (±20 %) from 1 to 8 processes"))
        else:
            rows.append(("implicit on several processes", "not run (no build/app/pdshell_mpi)",
                         "iterations flat (±20 %)"))
    print(f"\n# The speed issue's table, measured in this run (load {load()} at the end)\n")
    print("| quantity | now | target |\n|---|---|---|")
    for q, now, target in rows:
        print(f"| {q} | {now} | {target} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lammps", action="store_true",
                    help="also run LAMMPS peri/lps (installs Debian's lammps if missing)")
    ap.add_argument("--min-time", default="1", help="Google Benchmark min time per case [s]")
    ap.add_argument("--all", action="store_true",
                    help="also the solver rows (explicit, static, accuracy, quasi-static, processes)")
    ap.add_argument("--million", action="store_true",
                    help="with --all: the 10^6-point static solve on 2 processes too")
    a = ap.parse_args()
    n = int(os.environ.get("PDSHELL_BENCH_N", "1000"))
    loads = [("start", load())]
    bw = stream([1, 2])
    loads.append(("after STREAM", load()))
    res = {}
    # The default (corrected) formulation and the seed's, in one run: the A/B of the two.
    for g in ("Plate", "PlateSeed", "Panel", "PanelSeed"):
        res[g] = kernel(g, a.min_time)
        loads.append((f"after {g}", load()))
    lmp, why = (None, "not asked (--lammps)")
    if a.lammps:
        lmp, why = lammps(int(os.environ.get("LAMMPS_L", "40")),
                          int(os.environ.get("LAMMPS_STEPS", "10")), True)
        loads.append(("after LAMMPS", load()))

    print(f"# pdshell kernel benchmark, PDSHELL_BENCH_N={n} ({n}x{n} points per geometry)")
    print(f"STREAM triad: 1 thread {bw[1] / 1e9:.2f} GB/s, 2 threads {bw[2] / 1e9:.2f} GB/s")
    isa = res["Plate"][1].get("label", "?")
    print(f"force kernel instruction set: {isa} (PDSHELL_KERNEL_ISA=baseline|avx2|avx512 forces one)")
    print()
    print("| geometry | threads | points | bonds | time / force eval | bond evals / s | "
          "streamed B / bond | memory-bound rate | fraction | model B / bond | RSS B / bond | "
          "peak B / bond |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for g, rows in res.items():
        for t in sorted(rows):
            b = rows[t]
            bound = bw[t] / b["stream_B/bond"]
            name = ("plate" if g.startswith("Plate") else "cylinder panel") + \
                (" (seed)" if g.endswith("Seed") else "")
            print(f"| {name} | {t} | {b['points']:.0f} | "
                  f"{b['bonds']:.4g} | {b['real_time']:.1f} {b['time_unit']} | "
                  f"{b['bond_evals/s'] / 1e6:.1f} M | {b['stream_B/bond']:.1f} | "
                  f"{bound / 1e6:.0f} M | {b['bond_evals/s'] / bound:.0%} | {b['model_B/bond']:.0f} | "
                  f"{b['rss_B/bond']:.0f} | {b['peak_B/bond']:.0f} |")
    for g, rows in res.items():
        if 1 in rows and 2 in rows:
            print(f"\n{g}: 2-thread speed-up {rows[2]['bond_evals/s'] / rows[1]['bond_evals/s']:.2f}x")
    for g in ("Plate", "Panel"):
        for t in sorted(res[g]):
            if t in res[g + "Seed"]:
                r = res[g][t]["real_time"] / res[g + "Seed"][t]["real_time"]
                print(f"{g}, {t} thread(s): time per force evaluation, default (corrected) / seed "
                      f"= {r:.3f}")
    print()
    if lmp:
        ours = res["Plate"][1]["bond_evals/s"]
        print(f"LAMMPS ({lmp['version']}) peri/lps, 1 core: {lmp['atoms']} atoms, {lmp['bonds']} "
              f"bonds, {lmp['steps']} steps, pair time {lmp['pair_s']:.3f} s -> "
              f"{lmp['rate'] / 1e6:.2f} M bond evals/s per core; pdshell plate 1 thread / LAMMPS "
              f"= {ours / lmp['rate']:.2f}x")
    else:
        print(f"LAMMPS: skipped, {why}")
    print("load average (1 min): " + ", ".join(f"{k} {v}" for k, v in loads))
    if a.all:
        solver_rows(n, res, bw, lmp, a.million)


if __name__ == "__main__":
    sys.exit(main())
