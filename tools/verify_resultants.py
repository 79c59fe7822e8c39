#!/usr/bin/python3
"""pdshell's stress resultants (points.csv) against the CalculiX section forces (seed §7.1).

usage: tools/verify_resultants.py [--pdshell build/app/pdshell] [--work DIR] [--n 150]
                                  [--cases L10,L100] [--formulations seed,corrected]
                                  [--convergence 75,150,300] [--convergence-formulation corrected]
                                  [--ref-alt L10=CSV,L100=CSV]
                                  [--md FILE] [--check NAME=BOUND,...]

Runs build/app/pdshell on examples/01_flat_shell/case.yaml (L/h = 10) and thin.yaml
(L/h = 100) at N x N points (--set shell.geometry.nx=N shell.geometry.ny=N, plots and vtu
off) with each formulation of tools/accuracy.py named in --formulations:

  seed       the seed's formulation (fictitious-layer clamp);
  corrected  the default formulation (docs/model.md §12);
  lc+mirror  the seed's with model.lattice_correction=true and the mirrored clamp
             (shell.clamped=[] 'shell.supports=[{edge: left, mirror: [ux, uy, uz, rx, ry, rz]}]').

It interpolates the FEA resultants (tests/reference/flat_shell_L10_ccx_resultants.csv,
..._L100_..., written by tools/fea/flat_shell_ccx.py --resultants: through-thickness
integrals of ccx's expanded nodal stresses on the 81 x 81 corner grid) bilinearly to the PD
points (the interpolation of tools/accuracy.py) and reports the relative L2 error
e = ||R_PD - R_FEA|| / ||R_FEA|| in % of N11 N22 N12 M11 M22 M12 Q1 Q2 (plate in the x-y
plane: 1 = x, 2 = y, normal +z) over

  interior   the points at least 2 delta = 2 * 3.015 / N from every edge;
  all        every material point.

A component is judged (no *) where its FEA norm over the same points is at least 5 % of its
group's largest ((N11, N22, N12), (M11, M22, M12), (Q1, Q2)), as in docs/accuracy.md.

--convergence LIST: also the L/h = 10 case with --convergence-formulation (corrected) at these N (interior mask 2 delta
of each N).  --ref-alt CASE=CSV,...: the difference between the committed reference and
another FEA resultant CSV (a coarser mesh), with the same interpolation and masks at the
first --n: the reference's own uncertainty.  --md FILE: also write the tables there.
--check NAME=BOUND,...: test mode (the ctest): exit 1 unless the interior error of each named
component (every case and formulation run) is below BOUND %, NAME `judged` for every judged
component; exit 77 without numpy. --check-fixed D: check the region at least D from every edge
instead of the interior.
Needs /usr/bin/python3 with numpy.
"""
import argparse
import os
import shutil
import sys
import tempfile
import time

try:
    import numpy as np
except ImportError:  # the ctest skips (SKIP_RETURN_CODE 77)
    print("verify_resultants.py: numpy missing, skipped")
    sys.exit(77)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NAMES = ["N11", "N22", "N12", "M11", "M22", "M12", "Q1", "Q2"]
GROUPS = [NAMES[0:3], NAMES[3:6], NAMES[6:8]]
M_HORIZON = 3.015  # the examples' model.horizon_factor
CASES = {
    "L10": dict(yaml="examples/01_flat_shell/case.yaml",
                ref="tests/reference/flat_shell_L10_ccx_resultants.csv", label="L/h = 10"),
    "L100": dict(yaml="examples/01_flat_shell/thin.yaml",
                 ref="tests/reference/flat_shell_L100_ccx_resultants.csv", label="L/h = 100"),
}
# The formulations of tools/accuracy.py (one list: seed, corrected, ...), and lc+mirror: the
# seed's formulation with the lattice correction and the mirrored clamp only (the corrected
# formulation's surface-corrected weights make the derived fields worse near edges,
# docs/verification.md).
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import accuracy  # noqa: E402

FORMULATIONS = {tag: sets({}) for tag, _, sets in accuracy.FORMULATIONS}
FORMULATIONS["lc+mirror"] = ["model.formulation=seed", "model.lattice_correction=true"] + accuracy.mirror("left")


read = accuracy.read  # a CSV as {column: array}


def interp(ref, px, py):
    """Bilinear interpolation of every NAMES column of a regular-grid CSV to (px, py)."""
    xs, ys = np.unique(ref["x"]), np.unique(ref["y"])
    x, y = np.clip(px, xs[0], xs[-1]), np.clip(py, ys[0], ys[-1])
    i = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, xs.size - 2)
    j = np.clip(np.searchsorted(ys, y, side="right") - 1, 0, ys.size - 2)
    tx, ty = (x - xs[i]) / (xs[i + 1] - xs[i]), (y - ys[j]) / (ys[j + 1] - ys[j])
    out = {}
    for k in NAMES:
        g = np.zeros((ys.size, xs.size))
        g[np.searchsorted(ys, ref["y"]), np.searchsorted(xs, ref["x"])] = ref[k]
        out[k] = ((1 - tx) * (1 - ty) * g[j, i] + tx * (1 - ty) * g[j, i + 1] +
                  (1 - tx) * ty * g[j + 1, i] + tx * ty * g[j + 1, i + 1])
    return out


def masks(px, py, n, L=1.0, W=1.0, fixed=None):
    """interior: >= 2 delta (of this N) from every edge; fixed: >= `fixed` from every edge
    (the same region for every N); all points."""
    d = np.minimum(np.minimum(px, L - px), np.minimum(py, W - py))
    out = {"interior": d >= 2 * M_HORIZON * L / n - 1e-12}
    if fixed is not None:
        out[f"≥ {fixed:.4g} from the edges"] = d >= fixed - 1e-12
    out["all"] = np.ones(px.shape, bool)
    return out


def regions(px, py, n, L=1.0, W=1.0):
    """The boundary layers of width 2 delta: the clamp x < 2 delta, the loaded edge
    x > L - 2 delta, and the free edges y < 2 delta or y > W - 2 delta between them."""
    b = 2 * M_HORIZON * L / n
    clamp, loaded = px < b, px > L - b
    free = ((py < b) | (py > W - b)) & ~clamp & ~loaded
    return {"clamp layer": clamp, "free-edge layers": free, "loaded-edge layer": loaded}


def errors(P, F, mask):
    """{name: (relative L2 error %, judged)} over the points in mask."""
    res = {}
    for group in GROUPS:
        norms = {k: np.linalg.norm(F[k][mask]) for k in group}
        top = max(norms.values())
        for k in group:
            e = 100 * np.linalg.norm(P[k][mask] - F[k][mask]) / norms[k]
            res[k] = (e, norms[k] >= 0.05 * top)
    return res


def run_pdshell(pdshell, case, n, form, work):
    sets = [f"shell.geometry.nx={n}", f"shell.geometry.ny={n}"] + FORMULATIONS[form]
    return accuracy.run(pdshell, CASES[case], sets, work, f"{case}_{form}_{n}")


def fmt(res):
    return " | ".join(f"{res[k][0]:.2f}{'' if res[k][1] else '*'}" for k in NAMES)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pdshell", default=os.path.join(ROOT, "build", "app", "pdshell"))
    ap.add_argument("--work", help="output directory of the runs (default: a temp dir, deleted)")
    ap.add_argument("--n", type=int, default=150)
    ap.add_argument("--cases", default="L10,L100")
    ap.add_argument("--formulations", default="seed,corrected")
    ap.add_argument("--convergence", default="", help="e.g. 75,150,300 (L10, corrected)")
    ap.add_argument("--convergence-formulation", default="corrected")
    ap.add_argument("--ref-alt", default="", help="CASE=CSV,...: reference uncertainty")
    ap.add_argument("--md")
    ap.add_argument("--check", default="", help="NAME=BOUND,...: test mode")
    ap.add_argument("--check-fixed", type=float, default=0.0,
                    help="D: check the region >= D from every edge instead of the interior")
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="pdshell_resultants_")
    os.makedirs(work, exist_ok=True)
    refs = {c: read(os.path.join(ROOT, CASES[c]["ref"])) for c in a.cases.split(",")}
    bounds = {k: float(v) for k, v in (s.split("=") for s in a.check.split(",") if s)}
    t_all = time.time()
    lines, failed, region_lines = [], [], []
    head = ["| case | formulation | points | " + " | ".join(NAMES) + " | wall s |",
            "|---|---|---|" + "---|" * (len(NAMES) + 1)]
    try:
        lines += [f"Relative L2 error in %, N = {a.n} (δ = {M_HORIZON} Δx); `*`: not judged "
                  "(norm below 5 % of its group's).", ""] + head
        for case in a.cases.split(","):
            for form in a.formulations.split(","):
                P, wall = run_pdshell(a.pdshell, case, a.n, form, work)
                F = interp(refs[case], P["x"], P["y"])
                fixed = a.check_fixed if a.check_fixed > 0.0 else None
                checked = "interior" if fixed is None else f"≥ {fixed:.4g} from the edges"
                for lab, m in masks(P["x"], P["y"], a.n, fixed=fixed).items():
                    res = errors(P, F, m)
                    lines.append(f"| {CASES[case]['label']} | {form} | {lab} ({m.sum()}) | "
                                 f"{fmt(res)} | {wall:.1f} |")
                    print(lines[-1], flush=True)
                    if lab == checked:
                        # "judged=B": every judged component below B.
                        todo = [(k, b) for k, b in bounds.items() if k != "judged"]
                        if "judged" in bounds:
                            todo += [(k, bounds["judged"]) for k in NAMES if res[k][1]]
                        for k, b in todo:
                            if not res[k][0] < b:
                                failed.append(f"{case} {form} {k}: {res[k][0]:.3f} % >= {b} %")
                            else:
                                print(f"  ok: {case} {form} {k} {res[k][0]:.3f} % < {b} %")
                if not bounds:
                    for lab, m in regions(P["x"], P["y"], a.n).items():
                        region_lines.append(f"| {CASES[case]['label']} | {form} | {lab} "
                                            f"({m.sum()}) | {fmt(errors(P, F, m))} |")
        if region_lines:
            lines += ["", f"By region, N = {a.n} (layers of width 2δ; each component judged "
                      "within the region):", "",
                      "| case | formulation | points | " + " | ".join(NAMES) + " |",
                      "|---|---|---|" + "---|" * len(NAMES)] + region_lines
            print("\n".join(region_lines), flush=True)
        if a.convergence:
            ns = [int(v) for v in a.convergence.split(",")]
            fixed = 2 * M_HORIZON / min(ns)
            cf = a.convergence_formulation
            lines += ["", f"Convergence, {CASES['L10']['label']}, {cf}: interior "
                      f"(≥ 2δ of each N from the edges), the fixed region ≥ {fixed:.4g} "
                      f"(2δ at N = {min(ns)}) and all points:", ""] + head
            ref = refs.get("L10") or read(os.path.join(ROOT, CASES["L10"]["ref"]))
            for n in ns:
                P, wall = run_pdshell(a.pdshell, "L10", n, cf, work)
                F = interp(ref, P["x"], P["y"])
                for lab, m in masks(P["x"], P["y"], n, fixed=fixed).items():
                    lines.append(f"| {CASES['L10']['label']} N = {n} | {cf} | "
                                 f"{lab} ({m.sum()}) | {fmt(errors(P, F, m))} | {wall:.1f} |")
                    print(lines[-1], flush=True)
        if a.ref_alt:
            lines += ["", f"Reference uncertainty: the committed FEA resultants against a "
                      f"second FEA mesh, interpolated to the N = {a.n} PD points (e in %):", "",
                      "| case | other FEA CSV | points | " + " | ".join(NAMES) + " |",
                      "|---|---|---|" + "---|" * len(NAMES)]
            for item in a.ref_alt.split(","):
                case, path = item.split("=", 1)
                n = a.n
                g = (np.arange(n) + 0.5) / n
                px, py = [v.ravel() for v in np.meshgrid(g, g)]
                F = interp(refs[case], px, py)
                G = interp(read(path), px, py)
                for lab, m in masks(px, py, n).items():
                    lines.append(f"| {CASES[case]['label']} | {os.path.basename(path)} | "
                                 f"{lab} ({m.sum()}) | {fmt(errors(G, F, m))} |")
                    print(lines[-1], flush=True)
    finally:
        if not a.work:
            shutil.rmtree(work, ignore_errors=True)
    lines += ["", f"The script took {time.time() - t_all:.0f} s."]
    if a.md:
        with open(a.md, "w") as f:
            f.write("\n".join(lines) + "\n")
    if failed:
        print("FAILED:\n  " + "\n  ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
