#!/usr/bin/python3
"""ctest accuracy_corrected: the corrected formulation (model.formulation: corrected) against the
CalculiX references of tools/accuracy.py, at the cases' own resolution (N = 150, δ = 3.015 Δx).

Every judged local component must be within 1 % plus the reference's own uncertainty: the
relative L2 difference of the shell reference from its C3D20R solid in that component, where the
case has a solid (0 otherwise); the stiffened panel group by group (panel, stringers), each with
its own group's shell-vs-solid difference. Exit 0 when every case passes, 1 otherwise (each
failure listed).

usage: tests/check_accuracy.py PDSHELL WORKDIR [--formulation TAG] [--n N] [CASE_KEY ...]
       tests/check_accuracy.py PDSHELL WORKDIR --convergence N1,N2,...
--formulation TAG: a formulation of tools/accuracy.py other than 'corrected' (e.g. 'shear corr').
--n N: the flat cases at N x N points instead (the coarsest N at which the bound holds is the
sharper check: flat L/h = 10, 100, 1000 measure 0.86, 0.86, 0.82 % at N = 100, and 1.14, 1.20,
1.41 % at N = 75; docs/accuracy.md).
The second form runs flat L/h = 10 at N x N points for each N (fixed m = 3.015) and requires
every judged component's error to fall from each N to the next, unless it is below FLOOR at both
(the references are converged to about 0.1-0.3 %, tools/fea/README.md: below that a PD error is
not resolved; flat L/h = 10's un measures 0.10, 0.14, 0.13 % at N = 50, 100, 150).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tools"))
import accuracy as A  # noqa: E402

BOUND = 1.0  # %
FLOOR = 0.3  # %: the references' own convergence


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    exe, work = sys.argv[1], sys.argv[2]
    if len(sys.argv) == 5 and sys.argv[3] == "--convergence":
        return convergence(exe, work, [int(n) for n in sys.argv[4].split(",")])
    args = sys.argv[3:]
    n = None
    formulation = "corrected"
    if args[:1] == ["--formulation"]:
        formulation, args = args[1], args[2:]
    if args[:1] == ["--n"]:
        n, args = int(args[1]), args[2:]
    keys = args or ["flat L/h=10", "flat L/h=100", "flat L/h=1000", "heated plate",
                            "panel R=3", "panel R=1", "stiffened 2 stringers"]
    sets = dict((t, s) for t, _, s in A.FORMULATIONS)[formulation]
    refdir = os.path.join(A.ROOT, "tests", "reference")
    failed = []
    for key in keys:
        case = next(c for c in A.CASES if c["key"] == key)
        ref = A.read(os.path.join(refdir, case["ref"]))
        # The stiffened panel is judged group by group (panel, stringers), like tools/accuracy.py.
        def errors(points, reference):
            if case["kind"] == "stiffened":
                return A.errors_stiffened(points, reference, case)
            return {"": A.errors(points, reference, case["kind"])}
        grid = []
        if n is not None:
            if not case.get("n"):
                sys.exit(f"check_accuracy.py: --n needs a case with a grid, not '{key}'")
            grid = [f"{case['n'][0]}={n}", f"{case['n'][1]}={n}"]
        pts, wall = A.run(exe, case, sets(case) + grid, work, key.replace(" ", "_").replace("/", ""))
        res = errors(pts, ref)
        unc = {g: {k: 0.0 for k in A.NAMES} for g in res}
        if "solid" in case:
            r = errors(ref, A.read(os.path.join(refdir, case["solid"])))
            unc = {g: {k: r[g][k][0] for k in A.NAMES} for g in r}
        for g, rg in res.items():
            label = f"{key}: {g}" if g else key
            for k in A.NAMES:
                e, judged = rg[k]
                if not judged:
                    continue
                bound = BOUND + unc[g][k]
                ok = e <= bound
                print(f"{'ok  ' if ok else 'FAIL'} {label:14s} {k}: {e:.2f} % (bound {bound:.2f} %)")
                if not ok:
                    failed.append(f"{label} {k}: {e:.2f} % > {bound:.2f} %")
    if failed:
        print("FAILED:\n  " + "\n  ".join(failed))
        return 1
    return 0


def convergence(exe, work, ns):
    case = next(c for c in A.CASES if c["key"] == "flat L/h=10")
    sets = dict((t, s) for t, _, s in A.FORMULATIONS)["corrected"](case)
    ref = A.read(os.path.join(A.ROOT, "tests", "reference", case["ref"]))
    rows = []
    for n in ns:
        pts, _ = A.run(exe, case, sets + [f"{case['n'][0]}={n}", f"{case['n'][1]}={n}"], work, f"conv{n}")
        rows.append(A.errors(pts, ref, case["kind"]))
        print(f"N = {n}: " + A.fmt(rows[-1]), flush=True)
    failed = [f"{k}: {a[k][0]:.2f} % at N = {n0} -> {b[k][0]:.2f} % at N = {n1}"
              for (n0, a), (n1, b) in zip(zip(ns, rows), zip(ns[1:], rows[1:]))
              for k in A.NAMES if a[k][1] and b[k][1] and not b[k][0] < a[k][0]
              and max(a[k][0], b[k][0]) >= FLOOR]
    if failed:
        print("FAILED (not converging):\n  " + "\n  ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
