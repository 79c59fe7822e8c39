#!/usr/bin/env python3
"""Performance table of docs/performance.md (run through tools/bench.sh).

Runs, in one go: the STREAM-style triad (build/bench/pdshell_stream), the force-kernel
benchmark on a flat plate and on a cylindrical panel (build/bench/pdshell_bench, one process
per geometry so that its resident memory is its own), and optionally LAMMPS pair_style
peri/lps on a simple-cubic lattice. Prints one Markdown table and the machine's load.

Environment: PDSHELL_BENCH_N (points per side, default 1000 = 10^6 points), LAMMPS_L (lattice
cells per side, default 40), LAMMPS_STEPS (default 10).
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lammps", action="store_true",
                    help="also run LAMMPS peri/lps (installs Debian's lammps if missing)")
    ap.add_argument("--min-time", default="1", help="Google Benchmark min time per case [s]")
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


if __name__ == "__main__":
    sys.exit(main())
