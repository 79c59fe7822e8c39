#!/usr/bin/python3
"""Accuracy of pdshell's formulations against the CalculiX references in tests/reference.

usage: tools/accuracy.py [--pdshell build/app/pdshell] [--work /tmp/pdshell_accuracy]
                         [--md docs/accuracy.md] [--quick] [--cases KEY ...]

Runs the flat §7.1 plate (L/h = 10, 100 and 1000), the §7.2 curved panels (R = 3 and R = 1),
the heated plate (ΔT = 100 y, membrane only) and the two-stringer stiffened panel with each
formulation below, and compares local surface components with the references: u1, u2 (in
the surface: axial / x and hoop / y), un (along the normal), r1, r2 (rotations about those axes)
and rn (drilling, against the FEA's ½ curl, not judged). Relative L2 error over all material
points; FEA interpolated bilinearly to the PD points. The stiffened panel is compared part by
part: the panel in (axial, hoop, normal) like the curved panels, the stringers (both together)
in their plate frame (axis1 = x, axis2 = radial, normal). A component is judged (no *) where its
norm is at least 5 % of its group's ((u1, u2), (un), (r1, r2)) and the group is not negligible:
at least NEGLIGIBLE (1e-8) times the largest displacement group's norm, rotations times the
structure's size (the heated plate's un and r1, r2 are not judged). Also: the flat L/h = 10
case at N = 75, 150, 300 and m = 3.015, 4.015, 5.015 for the corrected formulation. Writes a
Markdown report (--md). Needs /usr/bin/python3 with numpy. --quick: N = 150 only, no studies;
--cases: only the cases whose key contains one of the given strings.
"""
import argparse, csv, os, subprocess, sys, time
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NAMES = ["u1", "u2", "un", "r1", "r2", "rn"]
CASES = [
    dict(key="flat L/h=10", yaml="examples/01_flat_shell/case.yaml", ref="flat_shell_L10_ccx.csv",
         solid="flat_shell_L10_solid_ccx.csv", kind="flat", n=("shell.geometry.nx", "shell.geometry.ny")),
    dict(key="flat L/h=100", yaml="examples/01_flat_shell/thin.yaml", ref="flat_shell_L100_ccx.csv",
         solid="flat_shell_L100_solid_ccx.csv", kind="flat", n=("shell.geometry.nx", "shell.geometry.ny")),
    dict(key="panel R=3", yaml="examples/02_curved_panel/case.yaml", ref="curved_panel_R3_ccx.csv",
         solid="curved_panel_R3_solid_ccx.csv", kind="curved", n=None),
    dict(key="panel R=1", yaml="examples/02_curved_panel/r1.yaml", ref="curved_panel_R1_ccx.csv",
         solid="curved_panel_R1_solid_ccx.csv", kind="curved", n=None),
    dict(key="flat L/h=1000", yaml="examples/01_flat_shell/very_thin.yaml", ref="flat_shell_L1000_ccx.csv",
         kind="flat", n=("shell.geometry.nx", "shell.geometry.ny")),
    dict(key="heated plate", yaml="examples/01_flat_shell/heated.yaml", ref="heated_plate_ccx.csv",
         kind="flat", n=("shell.geometry.nx", "shell.geometry.ny")),
    # parts in the case's order; the CSV's part column: 0 panel, 1 s1, 2 s2
    dict(key="stiffened 2 stringers", yaml="examples/03_stiffened_panel/two_stringers.yaml",
         ref="stiffened_panel_ccx.csv", solid="stiffened_panel_solid_ccx.csv", kind="stiffened",
         parts=["panel", "s1", "s2"], groups=[("panel", [0]), ("stringers", [1, 2])], n=None),
]
# A group whose reference norm is negligible is not judged: (un) or (r1, r2) below NEGLIGIBLE
# times the largest displacement group's norm (rotations times the structure's size, so in
# m). The heated plate's un and (r1, r2) are round-off of a membrane solution (<= 1e-9 of its
# (u1, u2)); the smallest load-driven group of these cases, (u1, u2) of L/h = 1000, is 2.8e-7
# of its un, so 1e-8 separates the two with a margin of 10 to 30 either way.
NEGLIGIBLE = 1e-8


def mirror(edge):
    """The clamp of a one-part case (`shell:`) as mirrored layers on edge."""
    return ["shell.clamped=[]",
            f"shell.supports=[{{edge: {edge}, mirror: [ux, uy, uz, rx, ry, rz]}}]"]


FORMULATIONS = [
    ("seed", "the seed's formulation (`model.formulation: seed`)", lambda c: ["model.formulation=seed"]),
    ("corrected", "`model.formulation: corrected`, the default (docs/model.md §12)", lambda c: ["model.formulation=corrected"]),
    ("ks 5/6", "corrected with the transverse shear factor 5/6", lambda c: ["model.formulation=corrected", "material.ks=0.8333333333333334"]),
    ("no coupling", "corrected without the curvature coupling", lambda c: ["model.formulation=corrected", "model.curvature_coupling=false"]),
    ("shear corr", "corrected with the shear correction and no stabilisation", lambda c: ["model.formulation=corrected", "model.shear_correction=true", "model.shear_stabilization=0"]),
]


def read(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = [h.strip() for h in next(r)]
        data = np.array([[float(v) for v in row] for row in r])
    return {k: data[:, i] for i, k in enumerate(head)}


def errors(points, ref, kind):
    """Relative L2 error (%) of each local component, and whether it is judged."""
    if kind == "flat":
        a, b, pa, pb = ref["x"], ref["y"], points["x"], points["y"]
    else:
        a, b = ref["x"], ref["theta_deg"]
        pa, pb = points["x"], np.degrees(np.arctan2(points["z"], points["y"]))
    F = {k: interp_grid(a, b, ref[k], pa, pb) for k in ["ux", "uy", "uz", "rx", "ry", "rz"]}
    P = {k: points[k] for k in F}
    if kind == "flat":
        local = lambda Q: [Q["ux"], Q["uy"], Q["uz"], Q["rx"], Q["ry"], Q["rz"]]
    else:
        th = np.radians(pb)

        def local(Q):
            out = []
            for p in "ur":
                x, y, z = Q[p + "x"], Q[p + "y"], Q[p + "z"]
                out += [x, -np.sin(th) * y + np.cos(th) * z, np.cos(th) * y + np.sin(th) * z]
            return out
    Fl, Pl = dict(zip(NAMES, local(F))), dict(zip(NAMES, local(P)))
    size = max(np.ptp(ref[c]) for c in ("x", "y", "z") if c in ref)
    return judge(Fl, Pl, size)


def judge(Fl, Pl, size):
    """{component: (relative L2 error in %, judged)}: judged where the component's norm is at
    least 5 % of its group's, the group is not negligible (NEGLIGIBLE), and it is not rn."""
    res = {}
    groups = (NAMES[:2], NAMES[2:3], NAMES[3:5], NAMES[5:])
    tops = [max(np.linalg.norm(Fl[k]) for k in g) for g in groups]
    umax = max(tops[0], tops[1])
    for group, top in zip(groups, tops):
        scale = top * (size if group[0].startswith("r") else 1.0)
        for k in group:
            n = np.linalg.norm(Fl[k])
            e = 100 * np.linalg.norm(Pl[k] - Fl[k]) / n if n > 0 else float("inf")
            res[k] = (e, k != "rn" and n >= 0.05 * top and scale >= NEGLIGIBLE * umax)
    return res


def errors_stiffened(points, ref, case):
    """Part by part: {group label: errors}; the panel in (axial, hoop, outward normal) like
    'curved', each stringer in its plate frame (axis1 = x, axis2 = radial, normal = axis1 x
    axis2). FEA interpolated bilinearly in the part's (s, t) to the PD points of that part
    (points.csv's part column; a joint point counts with the part it is listed in)."""
    out = {}
    pnames = case["parts"]
    ppart = np.asarray(points["part"])
    for label, parts in case["groups"]:
        Fl = {k: [] for k in NAMES}
        Pl = {k: [] for k in NAMES}
        for k in parts:
            R = {c: v[ref["part"] == k] for c, v in ref.items()}
            sel = ppart == pnames[k] if ppart.dtype.kind in "UO" else ppart == k
            P = {c: np.asarray(v)[sel] for c, v in points.items() if c != "part"}
            if k == 0:
                sa, ta = P["x"], np.degrees(np.arctan2(P["z"], P["y"]))
                frames = lambda th: (np.array([1.0 + 0 * th, 0 * th, 0 * th]),
                                     np.array([0 * th, -np.sin(th), np.cos(th)]),
                                     np.array([0 * th, np.cos(th), np.sin(th)]))
                eP = frames(np.radians(ta))
            else:
                # the stringer's plate frame from the reference rows: base (t = 0) to top
                base = np.array([R["x"][0], R["y"][0], R["z"][0]])
                top = np.argmax(R["t"])
                er = np.array([R["x"][top], R["y"][top], R["z"][top]]) - base
                er[0] = 0.0
                er /= np.linalg.norm(er)
                ex = np.array([1.0, 0.0, 0.0])
                e3 = np.cross(ex, er)
                sa = P["x"]
                ta = (np.stack([P["x"], P["y"], P["z"]], -1) - base) @ er
                eP = tuple(v[:, None] * np.ones(sa.size) for v in (ex, er, e3))
            Fi = {c: interp_grid(R["s"], R["t"], R[c], sa, ta) for c in ("ux", "uy", "uz", "rx", "ry", "rz")}
            for q, src in (("u", None), ("r", None)):
                for name, e in zip(NAMES[:3] if q == "u" else NAMES[3:], eP):
                    Fl[name].append(sum(Fi[q + c] * e[i] for i, c in enumerate("xyz")))
                    Pl[name].append(sum(P[q + c] * e[i] for i, c in enumerate("xyz")))
        Fl = {k: np.concatenate(v) for k, v in Fl.items()}
        Pl = {k: np.concatenate(v) for k, v in Pl.items()}
        size = max(np.ptp(ref[c]) for c in ("x", "y", "z"))
        out[label] = judge(Fl, Pl, size)
    return out


def interp_grid(a, b, v, pa, pb):
    """Bilinear interpolation of v given on the tensor grid of (a, b) to (pa, pb) (clipped)."""
    xs, ys = np.unique(a), np.unique(b)
    g = np.zeros((ys.size, xs.size))
    g[np.searchsorted(ys, b), np.searchsorted(xs, a)] = v
    x, y = np.clip(pa, xs[0], xs[-1]), np.clip(pb, ys[0], ys[-1])
    i = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, xs.size - 2)
    j = np.clip(np.searchsorted(ys, y, side="right") - 1, 0, ys.size - 2)
    tx, ty = (x - xs[i]) / (xs[i + 1] - xs[i]), (y - ys[j]) / (ys[j + 1] - ys[j])
    return ((1 - tx) * (1 - ty) * g[j, i] + tx * (1 - ty) * g[j, i + 1] +
            (1 - tx) * ty * g[j + 1, i] + tx * ty * g[j + 1, i + 1])


def run(pdshell, case, sets, work, tag):
    out = os.path.join(work, tag)
    cmd = [pdshell, "run", os.path.join(ROOT, case["yaml"]), "-o", out, "--set",
           "output.plots=false", "output.vtu=false"] + sets
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"accuracy.py: {' '.join(cmd)} failed:\n{p.stderr[-2000:]}")
    return read(os.path.join(out, "points.csv")), time.time() - t0


def fmt(res):
    return " | ".join(f"{res[k][0]:.2f}{'' if res[k][1] else '*'}" if np.isfinite(res[k][0])
                      else "–*" for k in NAMES)


def worst(res):
    return max((e for e, judged in res.values() if judged), default=float("nan"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pdshell", default=os.path.join(ROOT, "build", "app", "pdshell"))
    ap.add_argument("--work", default="/tmp/pdshell_accuracy")
    ap.add_argument("--md", default=os.path.join(ROOT, "docs", "accuracy.md"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--cases", nargs="+", help="only the cases whose key contains one of these "
                    "strings (default: all; the shell-vs-solid table and the study are kept)")
    ap.add_argument("--formulations", nargs="+", help="only these formulations (tags)")
    ap.add_argument("--study", nargs="+", default=["corrected", "shear corr"],
                    help="the formulations of the convergence study")
    ap.add_argument("--study-points", default=None, help="N:m,N:m,... (default: all nine)")
    a = ap.parse_args()
    if a.formulations:
        FORMULATIONS[:] = [f for f in FORMULATIONS if f[0] in a.formulations]
    os.makedirs(a.work, exist_ok=True)
    t_all = time.time()
    lines = ["# Accuracy of the formulations against CalculiX", "",
             "Generated by `tools/accuracy.py` (do not edit by hand: rerun it). Relative L2 error "
             "in %, over all material points, of the local surface components against the "
             "CalculiX shell references in `tests/reference/` (S8R for the flat plates, at L/h = 1000 "
             "with a plane-stress material; S8 with a plane-stress material for the panels and the "
             "stiffened panel, compared part by part, the stringers in their plate frame (x, radial, "
             "normal); how they were made: `tools/fea/README.md`). "
             "`*`: not judged (norm below 5 % of its group's, or a negligible group: below "
             f"{NEGLIGIBLE:g} of the largest displacement group, rotations × the structure's size); rn is the "
             "drilling rotation against the FEA's ½ curl (never judged); groups (u1, u2), (un), (r1, r2). "
             "Rows 'vs solid' compare the same PD result with a C3D20R solid (4 layers through the "
             "thickness, welded clamp: every node of the clamped face fixed): the plates "
             "`tools/fea/flat_shell_solid_ccx.py`, `tests/reference/flat_shell_L*_solid_ccx.csv`, the "
             "panels `tools/fea/curved_panel_solid_ccx.py` (edge load as a uniform traction over the "
             "thickness), `tests/reference/curved_panel_R*_solid_ccx.csv`, the two-stringer panel "
             "`tools/fea/stiffened_panel_solid_ccx.py` (the pressure as a traction on the inner face, "
             "stringers standing on the outer face), `tests/reference/stiffened_panel_solid_ccx.csv`. The first table gives the "
             "shell references against the solids, i.e. the references' own uncertainty: on the flat "
             "plates mostly the clamp's idealisation; on the panels at R = 1 (arc 2.6 h) the solid is "
             "softer than the one-layer shell, 3 % in u2 (tools/fea/README.md). N = 150 (panels: the "
             "examples' grids), δ = 3.015 Δx, implicit solver.", "",
             "Formulations (each adds to the previous row's options where it says +):", ""]
    for tag, desc, _ in FORMULATIONS:
        lines.append(f"* **{tag}**: {desc}")
    # the references' own uncertainty: each shell reference against its solid, with the
    # metric below (the shell CSV read as the 'PD' points)
    lines += ["", "The shell references against the solids (relative L2 in %, same metric; "
              "the shell CSV's nodes taken as the points):", "",
              "| case | " + " | ".join(NAMES) + " | worst judged |",
              "|---|" + "---|" * (len(NAMES) + 1)]
    for case in CASES:
        if "solid" in case:
            ref = read(os.path.join(ROOT, "tests", "reference", case["ref"]))
            solid = read(os.path.join(ROOT, "tests", "reference", case["solid"]))
            if case["kind"] == "stiffened":   # one row per group (panel, stringers)
                for label, res in errors_stiffened(ref, solid, case).items():
                    lines.append(f"| {case['key']}: {label}, shell vs solid | {fmt(res)} | {worst(res):.2f} |")
                    print(lines[-1], flush=True)
                continue
            res = errors(ref, solid, case["kind"])
            lines.append(f"| {case['key']}: shell vs solid | {fmt(res)} | {worst(res):.2f} |")
            print(lines[-1], flush=True)
    lines += ["", "| case | formulation | " + " | ".join(NAMES) + " | worst judged | wall s |",
              "|---|---|" + "---|" * (len(NAMES) + 2)]
    for case in CASES:
        if a.cases and not any(c in case["key"] for c in a.cases):
            continue
        for tag, _, sets in FORMULATIONS:
            pts, wall = run(a.pdshell, case, sets(case), a.work, f"{case['key']}_{tag}".replace(" ", "_").replace("/", ""))
            ref = read(os.path.join(ROOT, "tests", "reference", case["ref"]))
            if case["kind"] == "stiffened":
                for label, res in errors_stiffened(pts, ref, case).items():
                    lines.append(f"| {case['key']}: {label} | {tag} | {fmt(res)} | {worst(res):.2f} | {wall:.1f} |")
                    print(lines[-1], flush=True)
                if "solid" in case:  # the same PD result against the 3-D solid, per group
                    solid = read(os.path.join(ROOT, "tests", "reference", case["solid"]))
                    for label, res in errors_stiffened(pts, solid, case).items():
                        lines.append(f"| {case['key']}: {label}, vs solid | {tag} | {fmt(res)} | {worst(res):.2f} | |")
                        print(lines[-1], flush=True)
                continue
            res = errors(pts, ref, case["kind"])
            lines.append(f"| {case['key']} | {tag} | {fmt(res)} | {worst(res):.2f} | {wall:.1f} |")
            print(lines[-1], flush=True)
            if "solid" in case:  # the same PD result against the 3-D solid reference
                res = errors(pts, read(os.path.join(ROOT, "tests", "reference", case["solid"])), case["kind"])
                lines.append(f"| {case['key']}, vs solid | {tag} | {fmt(res)} | {worst(res):.2f} | |")
                print(lines[-1], flush=True)
    for study in ([] if a.quick else a.study):
        best = next(f for f in FORMULATIONS if f[0] == study)
        lines += ["", f"## Convergence of the flat plates, formulation {best[0]}", "",
                  "Refinement at fixed m = 3.015 (N = 50 … 300), the horizon factor at N = 150 "
                  "(m = 3.015, 4.015, 5.015: δ grows with m), and the horizon factor at a fixed "
                  "horizon δ ≈ 0.0201 (N = 150, 200, 250 with m = 3.015, 4.015, 5.015: more "
                  "neighbours in the same δ).", "",
                  "| case | N | m | " + " | ".join(NAMES) + " | worst judged |",
                  "|---|---|---|" + "---|" * (len(NAMES) + 1)]
        for case in CASES[:5]:
            if case["kind"] != "flat" or (a.cases and not any(c in case["key"] for c in a.cases)):
                continue
            ref = read(os.path.join(ROOT, "tests", "reference", case["ref"]))
            points = [(50, 3.015), (75, 3.015), (100, 3.015), (150, 3.015), (300, 3.015),
                      (150, 4.015), (150, 5.015), (200, 4.015), (250, 5.015)]
            if a.study_points:
                points = [(int(p.split(":")[0]), float(p.split(":")[1])) for p in a.study_points.split(",")]
            for n, m in points:
                sets = best[2](case) + [f"{case['n'][0]}={n}", f"{case['n'][1]}={n}", f"model.horizon_factor={m}"]
                tag = (case["key"] + "_" + study).replace(" ", "_").replace("/", "")
                pts, _ = run(a.pdshell, case, sets, a.work, f"conv_{tag}_{n}_{m}")
                res = errors(pts, ref, case["kind"])
                lines.append(f"| {case['key']} | {n} | {m} | {fmt(res)} | {worst(res):.2f} |")
                print(lines[-1], flush=True)
    lines += ["", "## What the tables say (read with the numbers above)", "",
              "* `corrected` is within 1 % of the CalculiX shell references in every judged "
              "component of the flat plates (L/h = 10, 100, 1000: worst 0.33, 0.41, 0.58 %), the "
              "heated plate (0.18 %) and the R = 3 panel (0.36 %); on the R = 1 panel r2 is 1.01 % "
              "(the shell reference itself differs from the C3D20R solid by 1.6 % in r2 and 3.2 % "
              "in u2). tests/check_accuracy.py (ctest accuracy_corrected) asserts 1 % plus each "
              "reference's own difference from its solid, the stiffened panel group by group; "
              "ctest accuracy_coarsest the flat plates at N = 100 already.",
              "* The two-stringer panel: against the S8 shell reference panel u1 5.1 % and stringers "
              "r2 8.2 %, but that reference is itself far from its C3D20R solid "
              "(tools/fea/stiffened_panel_solid_ccx.py): panel u1 14.3 %, r2 7.2 %, stringers r2 "
              "128 % (the first table). The stringer is a stubby rib (free height 0.0557 m above "
              "the panel, thickness 0.1 m): the knot that joins the S8 shells and the joint points "
              "of PD are both idealisations of a joint whose 3-D stiffness neither has; the solid's "
              "stringer r2 nearly vanishes at the root. PD is as far from the solid as the shell "
              "reference is (the 'vs solid' rows). So the case is within its bound, 1 % plus the "
              "reference's own uncertainty, in every judged component, but the bound is loose: "
              "u1 of the panel and r2 of the stringers are not resolved by any reference here.",
              "* Refinement at fixed m: the flat plates converge at about first order, monotonically "
              "(worst 1.89, 0.96, 0.61, 0.33, 0.15 % at N = 50, 75, 100, 150, 300 for L/h = 10; "
              "2.83 → 0.11 % for L/h = 100 and 3.12 → 0.30 % for L/h = 1000; ctest "
              "accuracy_convergence). The horizon factor at fixed N: every case stays within 1 % up "
              "to m = 5.015, but the error grows with m (worst 0.33, 0.51, 0.68 % at m = 3.015, "
              "4.015, 5.015 for L/h = 10; 0.41, 0.60, 0.84 % for L/h = 100; 0.58, 0.73, 0.95 % for "
              "L/h = 1000), because δ = m Δx grows with it: at a fixed δ (N = 150, 200, 250 with "
              "m = 3.015, 4.015, 5.015) the worst error stays (0.33, 0.33, 0.32 %; 0.41, "
              "0.40, 0.43 %; 0.58, 0.56, 0.60 %). The growth at fixed N is the nonlocal model's own "
              "O(δ²) and the shear stabilisation's softening α δ²/h² (L/h = 10, r1 without it: "
              "0.24 % at m = 3.015, 0.48 % at 5.015; with it 0.33, 0.68 %), no longer the free "
              "edges' lattice error: more neighbours in the same horizon do not make it worse.",
              "* The flat plates' in-plane edge load goes on as the boundary forces of the uniform "
              "membrane state it induces (`edge_load` `in_plane: consistent`, docs/model.md §4): on "
              "the edge row alone (`in_plane: row`) u2 was 0.59, 0.58, 0.54 % (L/h = 10, 100, 1000 "
              "at 150²) and converged as 1.72, 1.14, 0.86, 0.59, 0.32 % (L/h = 10), from a disturbed "
              "layer along the loaded edge; consistent: 0.21, 0.20, 0.13 % and 0.76 … 0.15 %.",
              "* The surface and dilatation corrections are fitted family by family (docs/model.md "
              "§3.2). The earlier global fit of one symmetric weight per bond made every family "
              "exact but rippled into the interior with a period of about δ: with it L/h = 10 had "
              "r1 0.62 % (now 0.33) and grew to 1.20 % at m = 5.015 (now 0.68), R = 1 had r2 1.90 % "
              "(now 1.01), R = 3 0.68 % (now 0.36), and the interior Q2 of the stress resultants was "
              "34 % (now 11 %; docs/verification.md).",
              "* What each piece does (measured on these cases): the lattice correction and the "
              "mirrored clamp remove the seed's membrane error (u1, u2); the surface correction "
              "halves u2 and un on the plates, and its dilatation correction halves u2 again "
              "(measured with the earlier global fit: L/h = 10: 0.66 → 0.38 %, L/h = 100: 0.64 → "
              "0.35 %, r1 + 0.04 %); the variational "
              "drilling term (kT = 0.25) makes rn follow ½ curl on the panels (to 7 % at R = 3, "
              "21 % at R = 1) and costs the plates' u2 0.1 % (before the dilatation correction: "
              "0.54 → 0.66 % at L/h = 10; 1.09 % with kT = 1, docs/model.md §3); the shear "
              "stabilisation (α = 0.5, chosen from 0.25, 0.35, 0.5 and 1 on the flat cases) removes "
              "the thin plates' locking (δ = 20 h at L/h = 1000); ks = 1 takes the thick plate's r1 "
              "from 2.4 % (the 'ks 5/6' rows) to 0.6 %, and is also closer to the C3D20R solid, not "
              "only to the one-layer S8R whose kinematics give ks = 1; the edge load on the edge "
              "line helps only with it; the curvature coupling takes the R = 1 panel's u2 from 8 % "
              "to 0.9 % and the stiffened panel's u2 from 3.2 % to 0.7 % (the 'no coupling' rows).",
              "* `shear corr` (`model.shear_correction: true`, `shear_stabilization: 0`; off by default, docs/model.md §3.4) takes the parasitic shear −ξ² w‴/12 out of the bond shear instead of softening the shear, and gives the clamp the image that continues a clamped Kirchhoff field evenly. At 150² the flat plates' worst judged component is 0.32, 0.27, 0.23 % (L/h = 10, 100, 1000; un of L/h = 1000 0.02 % against 0.58 %), the curved and stiffened cases as with the default (R = 3 0.36 %, R = 1 1.00 %); ctest accuracy_shear_correction asserts the flat plates at N = 100 (0.58, 0.49, 0.66 %). It converges monotonically at fixed m from N = 75 on, faster than the default on the thin plates (L/h = 1000: 1.66, 0.66, 0.23, 0.09 % at N = 75, 100, 150, 300, against 1.41, 0.82, 0.58, 0.30 %), but locks at N = 50 (5.81 %, δ = 60 h: the clamp image's coupling acts along the edge normal only, and the error sits at the clamp's corners with the free edges). The horizon study still grows with m at fixed N (L/h = 10: 0.32, 0.48, 0.63 %; L/h = 1000: 0.23, 0.49, 1.22 %) and stays at fixed δ (0.32, 0.32, 0.31 %; 0.23, 0.23, 0.25 %): the growth is r1 in the free-edge layers (at L/h = 100, m = 5.015, 89 % of r1's squared error lies within 0.05 of the two free edges), where a truncated family's bond sums cannot be first-order consistent with non-negative weights. Its cost: the three passes are scalar code, 6.7× (plate) and 3.3× (panel) the default kernel's time per force evaluation at 300², 1 thread (bench/kernel_bench.cpp BM_PlateShear, BM_PanelShear), and GMRES needs 152 iterations at L/h = 1000 (36 with the default), whose preconditioner lacks the curvature coupling."]
    lines += ["", f"The whole script took {time.time() - t_all:.0f} s."]
    with open(a.md, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
