#!/usr/bin/env python3
"""Growth of the static and explicit solvers with the number of points (docs/performance.md).

Static: `pdshell run examples/01_flat_shell/case.yaml` (implicit) at nx = ny = N for each N of
--static, wall time and peak resident memory from /usr/bin/time -f "%e %M", and the fitted
exponent b of time ∝ N_points^b (least squares in log-log over the sizes given).
Explicit: a clamped plate (h = 0.01 m, steel) set moving by a uniform velocity, nx = ny = N for
each N of --explicit, dt = 1e-9 s (below the stable step of every size here); the time per step
is read from the solver's progress lines as they arrive, which leaves out the set-up (model
build and the stable-step power iteration, reported apart).
Quasi-static: the Griffith centre-crack plate (tests/data/griffith.yaml, displacement control,
implicit equilibrium and breaking rounds per step) at nx = N, ny = 1.5 N for each N of
--quasi-static, 40 steps up to 1.0 σc (the crack starts to grow but does not run through: the
step where it runs across the plate costs more than all others together and ends the run); the time per load step is the solve's time (from the "solving with" line to
the solver's summary line, as they arrive) over the number of steps, a mean over the whole
history (the steps where the crack runs take more rounds), with the run's solver iterations and
preconditioner factorisations.
    tools/scaling.py --static 100 150 300 --explicit 100 200 300 --quasi-static 40 80 --threads 2
Processes: with --processes 1 2 4 8 the explicit plate runs on pdshell_mpi (mpirun beyond one),
--threads OpenMP threads each, with the speed-up and efficiency against the first count and rank
0's halo and communication per step (from its log line).
    tools/scaling.py --static --explicit 400 --processes 1 2 4 8 --threads 1
and with --static the implicit solve of both preconditioners (docs/cluster.md):
    tools/scaling.py --static 100 --explicit --processes 1 2 4 8 --threads 1 [--static-case thin.yaml]
"""
import argparse
import math
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PDSHELL = os.environ.get("PDSHELL", os.path.join(ROOT, "build", "app", "pdshell"))
PDSHELL_MPI = os.environ.get("PDSHELL_MPI", os.path.join(ROOT, "build", "app", "pdshell_mpi"))


def load():
    with open("/proc/loadavg") as f:
        return f.read().split()[0]


def timed(args, threads, cwd):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    env.setdefault("OMP_WAIT_POLICY", "passive")
    r = subprocess.run(["/usr/bin/time", "-f", "TIME %e %M"] + args, env=env, cwd=cwd,
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(args)} failed:\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")
    m = re.findall(r"TIME ([0-9.]+) ([0-9]+)", r.stderr)[-1]
    return float(m[0]), int(m[1]) * 1024, r.stdout + r.stderr


def fit_exponent(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


def static(sizes, threads, d, processes=None, preconditioner=None, case_yaml="case.yaml",
           extra=()):
    """processes = NP: pdshell_mpi on NP processes (mpirun beyond one) with
    solver.preconditioner = preconditioner; peak RSS is then that of the largest process.
    extra: further --set assignments."""
    rows = []
    case = os.path.join(ROOT, "examples", "01_flat_shell", case_yaml)
    for n in sizes:
        cmd = [PDSHELL, "run", case, "-o", os.path.join(d, f"s{n}"), "--set",
               f"shell.geometry.nx={n}", f"shell.geometry.ny={n}", "output.plots=false"] + list(extra)
        if processes is not None:
            cmd[0] = PDSHELL_MPI
            cmd += ["output.vtu=false", f"solver.preconditioner={preconditioner}"]
            if processes > 1:
                cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(processes),
                       "-x", "OMP_NUM_THREADS", "-x", "OMP_WAIT_POLICY"] + cmd
        wall, rss, log = timed(cmd, threads, d)
        m = re.search(r"(\d+) material points", log)
        pts = int(m.group(1)) if m else n * n
        ready = re.search(r"preconditioner ready in ([0-9.]+) s", log)
        gmres = re.search(r"implicit: (\d+) iterations, relative residual (\S+), ([0-9.]+) s", log)
        solver = (f"set-up {ready.group(1)} s, {gmres.group(1)} GMRES it. to {gmres.group(2)} in "
                  f"{gmres.group(3)} s" if ready and gmres else "")
        rows.append((n, pts, wall, rss, solver, load()))
        print(f"static {n}x{n}: {wall:.2f} s, peak {rss / 1e6:.0f} MB, load {rows[-1][-1]}",
              file=sys.stderr)
    return rows


PLATE = """material: {{E: 200.0e9, nu: 0.3, rho: 7850.0}}
shell:
  geometry: {{type: plate, length: 1.0, width: 1.0, nx: {n}, ny: {n}}}
  thickness: 0.01
  clamped: [left]
initial_velocity:
  - {{velocity: [0, 0, 1.0]}}
solver: {{type: explicit, dt: 1.0e-9, end_time: {end}, energy_every: 1000000}}
output: {{plots: false, vtu: false}}
"""


def explicit(sizes, threads, d, seconds, processes=None):
    """Time per step from the solver's own progress lines (every 2 s): the steps between the
    first and the last line over the time between them, read as the lines arrive. This leaves
    out the set-up (model build, stable-step power iteration), which dominates short runs.
    processes = NP: pdshell_mpi on NP processes (mpirun; NP = 1 without it), whose log also
    gives rank 0's halo and communication per step."""
    rows = []
    for n in sizes:
        # Enough steps for about `seconds` of stepping at ~1.5e8 bond evaluations/s (2 threads,
        # the flat plate's kernel), 28 bonds/point.
        k = max(30, int(seconds * 1.5e8 / (28 * n * n)))
        path = os.path.join(d, f"e{n}.yaml")
        with open(path, "w") as f:
            f.write(PLATE.format(n=n, end=f"{k * 1e-9:.6e}"))
        env = dict(os.environ, OMP_NUM_THREADS=str(threads))
        env.setdefault("OMP_WAIT_POLICY", "passive")
        cmd = [PDSHELL, "run", path, "-o", os.path.join(d, f"e{n}")]
        if processes is not None:
            cmd[0] = PDSHELL_MPI
            if processes > 1:
                cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(processes),
                       "-x", "OMP_NUM_THREADS", "-x", "OMP_WAIT_POLICY"] + cmd
        t_start = time.monotonic()
        p = subprocess.Popen(["/usr/bin/time", "-f", "TIME %e %M"] + cmd, env=env, cwd=d, text=True,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        marks, log, setup = [], [], None
        for line in p.stdout:
            now = time.monotonic()
            log.append(line)
            if "stable step" in line:
                setup = now - t_start
            m = re.search(r"explicit: step (\d+)/(\d+)", line)
            if m:
                marks.append((now, int(m.group(1))))
        if p.wait() != 0:
            raise RuntimeError("".join(log[-20:]))
        wall, rss = re.findall(r"TIME ([0-9.]+) ([0-9]+)", "".join(log))[-1]
        if len(marks) >= 2:
            per_step = (marks[-1][0] - marks[0][0]) / (marks[-1][1] - marks[0][1])
            over = f"over steps {marks[0][1]}..{marks[-1][1]}"
        else:  # a short run: from the stable-step line to the end (includes the final output)
            per_step = (time.monotonic() - t_start - setup) / k
            over = f"over all {k} steps (fewer than two progress lines: coarse; raise --seconds)"
        comm = re.search(r"communication per step of rank 0 \((\d+) owned \+ (\d+) halo points\): "
                         r"([0-9.]+) exchange rounds, ([0-9.]+) messages, ([0-9.]+) kB sent, "
                         r"([0-9.]+) reductions", "".join(log))
        rows.append((n, n * n, per_step, setup, int(rss) * 1024, load()) +
                    ((comm.groups() if comm else None),) * (processes is not None))
        print(f"explicit {n}x{n}: {per_step * 1e3:.1f} ms/step {over}, set-up {setup:.1f} s, "
              f"total {float(wall):.1f} s, load {rows[-1][5]}", file=sys.stderr)
    return rows


def progress_marks(args, env, pattern):
    """Runs args, returning (start, [(time, step)] of progress lines matching pattern, log)."""
    t_start = time.monotonic()
    p = subprocess.Popen(["/usr/bin/time", "-f", "TIME %e %M"] + args, env=env, text=True,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    marks, log = [], []
    for line in p.stdout:
        log.append(line)
        m = re.search(pattern, line)
        if m:
            marks.append((time.monotonic(), int(m.group(1) or 0)))
    if p.wait() != 0:
        raise RuntimeError("".join(log[-20:]))
    return t_start, marks, "".join(log)


def quasi_static(sizes, threads, d):
    """Time per load step: from the "solving with" line (model built) to the solver's summary
    line, over the number of steps; the model build and the outputs are left out."""
    rows = []
    case = os.path.join(ROOT, "tests", "data", "griffith.yaml")
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    env.setdefault("OMP_WAIT_POLICY", "passive")
    for n in sizes:
        ny = int(round(1.5 * n))
        t_start, marks, log = progress_marks(
            [PDSHELL, "run", case, "-o", os.path.join(d, f"q{n}"), "--set",
             f"shell.geometry.nx={n}", f"shell.geometry.ny={ny}",
             "solver.history=[[0,0],[1,0.7],[2,1.0]]", "solver.steps=40"],
            env, r"(?:solving with|quasi-static: \d+ solver iterations in all)()")
        wall, rss = re.findall(r"TIME ([0-9.]+) ([0-9]+)", log)[-1]
        steps = len(re.findall(r"quasi-static step\s+\d+/", log))  # ≤ 200 steps: every step reports
        total = re.search(r"quasi-static: (\d+) solver iterations in all, (\d+) preconditioner", log)
        per_step = (marks[-1][0] - marks[0][0]) / steps
        info = (f"{total.group(1)} solver iterations, {total.group(2)} factorisations over "
                f"{steps} steps" if total else "")
        rows.append((n, n * ny, per_step, float(wall), int(rss) * 1024, info, load()))
        print(f"quasi-static {n}x{ny}: {per_step * 1e3:.0f} ms/step, total {float(wall):.1f} s, "
              f"{info}, load {rows[-1][-1]}", file=sys.stderr)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--static", type=int, nargs="*", default=[100, 150, 300])
    ap.add_argument("--explicit", type=int, nargs="*", default=[100, 300])
    ap.add_argument("--quasi-static", type=int, nargs="*", default=[])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seconds", type=float, default=15.0, help="explicit: seconds of stepping")
    ap.add_argument("--processes", type=int, nargs="*", default=[],
                    help="pdshell_mpi on each of these process counts instead: the explicit "
                         "plate's speed-up and traffic, or with --static the implicit "
                         "iterations of both preconditioners (one process with factor: the "
                         "serial pdshell)")
    ap.add_argument("--static-case", default="case.yaml",
                    help="the examples/01_flat_shell case of --static (thin.yaml: L/h = 100)")
    a = ap.parse_args()
    print(f"threads {a.threads}; load average (1 min) at start {load()}")
    with tempfile.TemporaryDirectory() as d:
        if a.static and a.processes:
            print(f"\n§7.1 ({a.static_case}), implicit: GMRES iterations (solve s) per process count\n\n"
                  "| N × N | preconditioner | " + " | ".join(f"{p} process{'es' if p > 1 else ''}"
                                                         for p in a.processes) +
                  " |\n|---|---|" + "---|" * len(a.processes))
            for n in a.static:
                for pc in ("multigrid", "factor"):
                    cells = []
                    for np_ in a.processes:
                        if pc == "factor" and np_ == 1:  # the serial solver (CHOLMOD)
                            (_, _, _, _, s, _), = static([n], a.threads, d, None, None, a.static_case)
                        else:
                            (_, _, _, _, s, _), = static([n], a.threads, d, np_, pc, a.static_case)
                        m = re.search(r"(\d+) GMRES it\. to \S+ in ([0-9.]+) s", s)
                        cells.append(f"{m.group(1)} ({m.group(2)} s)" if m else "–")
                    print(f"| {n} × {n} | {pc} | " + " | ".join(cells) + " |", flush=True)
        elif a.static:
            rows = static(a.static, a.threads, d)
            print("\n| N × N | points | wall time | peak RSS | load | solver |\n|---|---|---|---|---|---|")
            for n, p, w, r, s, l in rows:
                print(f"| {n} × {n} | {p} | {w:.2f} s | {r / 1e6:.0f} MB | {l} | {s} |")
            if len(rows) > 1:
                print(f"\nfitted exponent, wall time ∝ points^b: b = "
                      f"{fit_exponent([r[1] for r in rows], [r[2] for r in rows]):.2f}; peak RSS: b = "
                      f"{fit_exponent([r[1] for r in rows], [r[3] for r in rows]):.2f}")
        if a.explicit and a.processes:
            print("\n| N × N | processes | time per step | speed-up | efficiency | rank 0: owned + halo "
                  "points | exchange rounds / step | messages / step | kB sent / step | reductions / step "
                  "| load |\n|---|---|---|---|---|---|---|---|---|---|---|")
            for n in a.explicit:
                base = None
                for np_ in a.processes:
                    (_, _, s, _, _, l, c), = explicit([n], a.threads, d, a.seconds, np_)
                    base = base or (s * np_ if np_ == a.processes[0] else None)
                    speed = base / s if base else float("nan")
                    cells = (f"{c[0]} + {c[1]} | {c[2]} | {c[3]} | {c[4]} | {c[5]}" if c else
                             "– | – | – | – | –")
                    print(f"| {n} × {n} | {np_} | {s * 1e3:.1f} ms | {speed:.2f} | "
                          f"{speed / np_:.2f} | {cells} | {l} |", flush=True)
        elif a.explicit:
            rows = explicit(a.explicit, a.threads, d, a.seconds)
            print("\n| N × N | points | time per step | set-up (build + stable step) | peak RSS | load |\n"
                  "|---|---|---|---|---|---|")
            for n, p, s, t0, r, l in rows:
                print(f"| {n} × {n} | {p} | {s * 1e3:.1f} ms | {t0:.1f} s | {r / 1e6:.0f} MB | {l} |")
            if len(rows) > 1:
                print(f"\nfitted exponent, time per step ∝ points^b: b = "
                      f"{fit_exponent([r[1] for r in rows], [r[2] for r in rows]):.2f}")
        if a.quasi_static:
            rows = quasi_static(a.quasi_static, a.threads, d)
            print("\n| N × 1.5N | points | time per load step | total | peak RSS | load | solver |\n"
                  "|---|---|---|---|---|---|---|")
            for n, p, s, w, r, info, l in rows:
                print(f"| {n} × {int(round(1.5 * n))} | {p} | {s * 1e3:.0f} ms | {w:.1f} s | "
                      f"{r / 1e6:.0f} MB | {l} | {info} |")
            if len(rows) > 1:
                print(f"\nfitted exponent, time per load step ∝ points^b: b = "
                      f"{fit_exponent([r[1] for r in rows], [r[2] for r in rows]):.2f}")


if __name__ == "__main__":
    sys.exit(main())
