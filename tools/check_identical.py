#!/usr/bin/python3
"""Behaviour-preserving changes: the outputs of every example (at the ctest resolutions) before
and after, byte for byte.

    tools/check_identical.py record BASELINE_DIR [--exe build/app/pdshell]
    ... change the code, rebuild ...
    tools/check_identical.py compare BASELINE_DIR [--exe build/app/pdshell]

The cases are the `example_test(...)` entries of tests/CMakeLists.txt (one list for both), run
with one OpenMP thread and plots off. Compared: every file a run writes (points.csv,
result.vtu, history.csv, energy.csv, probes.csv, result.pvd, series/, snapshots/,
checkpoint.bin), byte for byte; summary.json without its wall-time fields and the case
file's path (baseline and change may be two checkouts). PNG files are not
compared (matplotlib embeds nothing stable). Exit status 0 when everything is identical, 1
otherwise (each difference is listed), 2 on usage errors.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIME_KEYS = {"solve_wall_s", "setup_wall_s", "total_wall_s", "case_file"}  # + the checkout's path


def cases():
    text = open(os.path.join(HERE, "tests", "CMakeLists.txt")).read()
    out = []
    for m in re.finditer(r"^example_test\(([^)]*)\)", text, flags=re.M):
        words = m.group(1).split()
        name, case_file, _outdir, settings = words[0], words[1], words[2], words[3:]
        out.append((name, os.path.join(HERE, "examples", case_file), settings))
    if not out:
        sys.exit("check_identical: no example_test entries in tests/CMakeLists.txt")
    return out


def run_all(exe, dest):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    for name, case_file, settings in cases():
        out = os.path.join(dest, name)
        args = [exe, "run", case_file, "-o", out, "--set", *settings, "output.plots=false"]
        r = subprocess.run(args, env=env, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"check_identical: {name} failed (exit {r.returncode}):\n{r.stderr[-2000:]}")
        print(f"ran  {name}")


def files(root):
    for d, _, fs in os.walk(root):
        for f in fs:
            if not f.endswith(".png"):
                yield os.path.relpath(os.path.join(d, f), root)


def same(a, b, rel):
    if rel.endswith("summary.json"):
        ja, jb = json.load(open(a)), json.load(open(b))
        for k in TIME_KEYS:
            ja.pop(k, None), jb.pop(k, None)
        return ja == jb
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def main(argv):
    if len(argv) < 2 or argv[0] not in ("record", "compare"):
        print(__doc__, file=sys.stderr)
        return 2
    mode, base = argv[0], os.path.abspath(argv[1])
    exe = os.path.join(HERE, "build", "app", "pdshell")
    if "--exe" in argv:
        exe = os.path.abspath(argv[argv.index("--exe") + 1])
    if not os.access(exe, os.X_OK):
        print(f"check_identical: {exe} is not an executable (build first)", file=sys.stderr)
        return 2
    if mode == "record":
        if os.path.exists(base):
            shutil.rmtree(base)
        os.makedirs(base)
        run_all(exe, base)
        print(f"baseline in {base}")
        return 0
    if not os.path.isdir(base):
        print(f"check_identical: no baseline {base} (record one first)", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as now:
        run_all(exe, now)
        before, after = set(files(base)), set(files(now))
        bad = [f"only before: {f}" for f in sorted(before - after)]
        bad += [f"only after:  {f}" for f in sorted(after - before)]
        bad += [f"differs:     {f}" for f in sorted(before & after)
                if not same(os.path.join(base, f), os.path.join(now, f), f)]
        for line in bad:
            print(line)
        print(f"{len(before & after)} files compared, {len(bad)} differences")
        return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
