#!/usr/bin/env bash
# The distributed implicit solve (PETSc, solver/implicit_petsc.hpp; docs/cluster.md) against the
# serial one: a clamped plate with a mirrored edge (ghost points folded onto their partners), an
# edge load and a pressure, solved by the serial pdshell (CHOLMOD-preconditioned GMRES) and by
# pdshell_mpi (PETSc GMRES) with the multigrid preconditioner on 1 to 4 processes (whose
# iterations must stay flat) and additive Schwarz on 2 and 3, each to the relative residual 1e-10. A solve to the relative residual ε is C·ε from the exact solution, C ≤ κ(K); measured
# here against a 1e-13 solve, C ≤ 130 for u and 2e4 for r (in max |Δ| / max |·|: the rotations'
# moments weigh little in the residual norm). So two runs differ by ≤ 2 C ε: 2.6e-8 (u) and 4e-6
# (r); measured ≤ 1.2e-9 and 2.1e-6. Checked: u ≤ 1e-7, r ≤ 1e-4. A second plate has prescribed
# displacements and a temperature field (C ≈ 30 for u, 1.1e5 for r; measured 1.3e-9, 1.4e-5).
# The second plate's partial constraint (ux only on the right edge) makes pinned multigrid DOFs.
# A curved panel checks the curvature coupling's per-bond k_n on the distributed families.
# Also: solver.petsc_options reaches PETSc (point Jacobi does not converge in 5 iterations, and
# the error says so), and quasi-static on several processes is refused.
# Usage: mpi_implicit.sh PDSHELL PDSHELL_MPI MPIEXEC
set -u
serial="$1"
exe="$2"
mpiexec="${3:-mpirun}"
source "$(dirname "${BASH_SOURCE[0]}")/mpi_common.sh"

cat > "$tmp/plate.yaml" <<'YAML'
material: {E: 70.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 0.2, width: 0.1, nx: 30, ny: 15}
  thickness: 0.004
  clamped: [left]
  supports:
    - {edge: bottom, mirror: [uy, rx, rz]}
loads:
  - {type: edge_load, edge: right, force_per_length: [2.0e4, 1.0e3, -200.0]}
  - {type: pressure, value: 2.0e3}
solver: {type: implicit, tolerance: 1.0e-10}
output: {plots: false}
YAML

# Prescribed values (q0 ≠ 0) and thermal forces (f_int(0) ≠ 0): the operator's base state.
cat > "$tmp/thermal.yaml" <<'YAML'
material: {E: 70.0e9, nu: 0.3, alpha: 2.3e-5}
shell:
  geometry: {type: plate, length: 0.2, width: 0.1, nx: 30, ny: 15}
  thickness: 0.004
  clamped: [left]
constraints:
  - {set: right, dofs: [ux], value: 2.0e-5}
temperature: {expression: "40*x/0.2"}
loads:
  - {type: pressure, value: 1.0e3}
solver: {type: implicit, tolerance: 1.0e-10}
output: {plots: false}
YAML


"$serial" run "$tmp/plate.yaml" -o "$tmp/s" 2>"$tmp/s.log" || { echo "FAIL: serial"; cat "$tmp/s.log"; exit 1; }
# Both preconditioners: multigrid (GAMG, the default on several processes; also on one through
# PETSc when asked for) and factor (additive Schwarz, CHOLMOD subdomains).
declare -A its
for pc in multigrid factor; do
  [ $pc = multigrid ] && nps="1 2 3 4" pcname=gamg || nps="2 3" pcname=asm
  for np in $nps; do
    sets=()
    [ $pc = factor ] && sets=(--set solver.preconditioner=factor)
    [ $np = 1 ] && sets=(--set solver.preconditioner=multigrid)
    run $np "$tmp/plate.yaml" -o "$tmp/p$pc$np" "${sets[@]}" 2>"$tmp/p$pc$np.log" || { echo "FAIL: implicit $pc on $np"; cat "$tmp/p$pc$np.log"; exit 1; }
    grep -q "PETSc gmres / $pcname" "$tmp/p$pc$np.log" || { echo "FAIL: no 'PETSc gmres / $pcname' line ($pc on $np)"; cat "$tmp/p$pc$np.log"; fail=1; }
    its[$pc$np]=$(summary_field "$tmp/p$pc$np/summary.json" iterations)
    echo -n "implicit serial vs $pc on $np processes ($(summary_field "$tmp/s/summary.json" iterations) vs ${its[$pc$np]} GMRES iterations): "
    compare "$tmp/s/points.csv" "$tmp/p$pc$np/points.csv" 1e-7 1e-4 || fail=1
  done
done
# The multigrid's coarse space: iterations flat (within ±20 % of their mean) on 1 to 4 processes.
python3 - "${its[multigrid1]}" "${its[multigrid2]}" "${its[multigrid3]}" "${its[multigrid4]}" <<'PY' || fail=1
import sys
its = [int(v) for v in sys.argv[1:]]
mean = sum(its) / len(its)
dev = max(abs(v - mean) for v in its) / mean
ok = dev <= 0.2
print(("ok  " if ok else "FAIL") + f" multigrid iterations on 1-4 processes {its} (largest deviation from their mean {100 * dev:.0f} %, bound 20 %)")
sys.exit(0 if ok else 1)
PY
# serial_vs_2 NAME LABEL: $tmp/NAME.yaml serially and on 2 processes, points.csv compared.
serial_vs_2() {
  "$serial" run "$tmp/$1.yaml" -o "$tmp/$1_s" 2>"$tmp/$1_s.log" || { echo "FAIL: serial $1"; cat "$tmp/$1_s.log"; exit 1; }
  for pc in multigrid factor; do
    run 2 "$tmp/$1.yaml" -o "$tmp/$1_2$pc" --set solver.preconditioner=$pc 2>"$tmp/$1_2$pc.log" || { echo "FAIL: $1 $pc on 2"; cat "$tmp/$1_2$pc.log"; exit 1; }
    echo -n "implicit $2, serial vs $pc on 2 processes ($(summary_field "$tmp/$1_2$pc/summary.json" iterations) GMRES iterations): "
    compare "$tmp/$1_s/points.csv" "$tmp/$1_2$pc/points.csv" 1e-7 1e-4 || fail=1
  done
}
serial_vs_2 thermal "thermal + prescribed"
# A curved panel (curvature coupling: a k_n per bond, which must follow the families that the
# distribution reorders) with the default corrections (also the dilatation weights).
cat > "$tmp/panel.yaml" <<'YAML'
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: cylinder_panel, radius: 1.0, angle: [75.0, 90.0], length: 0.4, n_axial: 16, n_hoop: 16}
  thickness: 0.02
  clamped: [angle_min]
loads:
  - {type: pressure, value: 1.0e5}
solver: {type: implicit, tolerance: 1.0e-10}
output: {plots: false}
YAML
serial_vs_2 panel "curved panel"
# A PETSc option reaches the solver: point Jacobi does not converge in 5 iterations.
out=$(run 2 "$tmp/plate.yaml" -o "$tmp/bad" --set solver.max_iterations=5 \
      "solver.petsc_options=-pc_type jacobi" 2>&1) && { echo "FAIL: 5 Jacobi iterations converged"; fail=1; }
case "$out" in *"PETSc gmres / jacobi"*"did not converge"*) echo "ok   solver.petsc_options honoured" ;;
  *) echo "FAIL: petsc_options message: $out"; fail=1 ;; esac
out=$(run 2 "$tmp/plate.yaml" -o "$tmp/bad" --set solver.type=quasi_static 2>&1) && { echo "FAIL: quasi_static on 2 accepted"; fail=1; }
case "$out" in *"solver.type"*"not distributed yet"*) echo "ok   quasi_static on 2 processes refused" ;;
  *) echo "FAIL: quasi_static message: $out"; fail=1 ;; esac
[ $fail -eq 0 ] && echo "mpi implicit: all passed"
exit $fail
