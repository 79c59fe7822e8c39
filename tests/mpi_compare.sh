#!/usr/bin/env bash
# The same cases on 1, 2 (and 3) MPI processes (docs/cluster.md): an explicit plate with a load
# history, a temperature history, mirrored layers and bond breaking, and an ADR static plate.
# Explicit: max |Δq| / max |q| ≤ 1e-10 (measured: 0, the runs agree bit for bit) and the same
# broken bonds; a checkpoint written on 2 processes continues on 1 to the uninterrupted run's
# end. ADR: both runs reach the relative residual 1e-6, in a different number of iterations (its
# damping is a global sum, summed in another order); their q differ by ≤ 1e-4 of max |q|
# (measured 1e-7 for u, 4e-6 for r; at that residual either is 2.4e-4 (u) and 1.8e-2 (r) from
# the converged solution). A solver that is not distributed is refused; a collective error is
# reported once.
# Usage: mpi_compare.sh PDSHELL_MPI MPIEXEC [petsc]   (petsc: pdshell_mpi was built with PETSc)
set -u
exe="$1"
mpiexec="${2:-mpirun}"
petsc="${3:-}"
source "$(dirname "${BASH_SOURCE[0]}")/mpi_common.sh"

cat > "$tmp/explicit.yaml" <<'YAML'
material: {E: 200.0e9, nu: 0.3, rho: 7850.0, alpha: 1.2e-5, Gc: 0.2}
shell:
  geometry: {type: plate, length: 0.12, width: 0.12, nx: 12, ny: 12}
  thickness: 0.01
  clamped: [left]
  supports:
    - {edge: bottom, mirror: [uy, rx, rz]}
initial_velocity:
  - {box: [[0.06, -1, -1], [1, 1, 1]], velocity: [0, 0, 20.0]}
loads:
  - {type: edge_load, edge: right, force_per_length: [2.0e5, 0.0, 0.0]}
  - {type: gravity, acceleration: [0, 0, -9.81]}
temperature:
  - {value: 30.0, where: "x > 0.08", history: [[0, 0], [4.0e-4, 1]]}
solver: {type: explicit, end_time: 8.0e-4, output_every: 60, energy_every: 7,
         checkpoint_every: 50, damping: 200.0, history: [[0, 0], [4.0e-4, 1], [8.0e-4, 0.5]]}
output: {plots: false}
YAML
cat > "$tmp/adr.yaml" <<'YAML'
material: {E: 70.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 0.16, width: 0.08, nx: 16, ny: 8}
  thickness: 0.004
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [1.0e4, 0.0, -100.0]}
solver: {type: adr, tolerance: 1.0e-6}
output: {plots: false}
YAML


for np in 1 2 3; do
  run $np "$tmp/explicit.yaml" -o "$tmp/e$np" 2>"$tmp/e$np.log" || { echo "FAIL: explicit on $np"; cat "$tmp/e$np.log"; exit 1; }
done
b1=$(summary_field "$tmp/e1/summary.json" broken_bonds)
[ "$b1" -gt 0 ] || { echo "FAIL: no bond broke"; fail=1; }
for np in 2 3; do  # 3: a process with two neighbours, a bisection into unequal halves
  echo -n "explicit 1 vs $np processes: "; compare "$tmp/e1/points.csv" "$tmp/e$np/points.csv" 1e-10 1e-10 1e-10 || fail=1
  # The stress resultants too: Q reads the neighbours' M, which the halo gets from its owners.
  /usr/bin/python3 - "$tmp/e1/points.csv" "$tmp/e$np/points.csv" $np <<'PY' || fail=1
import csv, math, sys
a, b = (list(csv.DictReader(open(f))) for f in sys.argv[1:3])
worst = 0.0
for c in ["N11", "N22", "N12", "M11", "M22", "M12", "Q1", "Q2", "vm_top", "vm_bottom"]:
    fa = [float(x[c]) for x in a]
    m = max(abs(v) for v in fa if math.isfinite(v))
    d = max(abs(v - float(y[c])) for v, y in zip(fa, b) if math.isfinite(v))
    worst = max(worst, d / m)
print(("ok   " if worst <= 1e-9 else "FAIL: ") + f"resultants 1 vs {sys.argv[3]} processes: max relative difference {worst:.2e}")
sys.exit(0 if worst <= 1e-9 else 1)
PY
  bn=$(summary_field "$tmp/e$np/summary.json" broken_bonds)
  if [ "$b1" = "$bn" ]; then echo "ok   broken bonds $b1 on 1 and $np processes"
  else echo "FAIL: broken bonds $b1 (1 process) vs $bn ($np)"; fail=1; fi
done
# The merged result.vtu keeps the serial surface: its cell arrays (inflated) are the same.
cells() { python3 - "$1" <<'PY'
import re, struct, sys, zlib
head, data = open(sys.argv[1], "rb").read().split(b'<AppendedData encoding="raw">', 1)
data = data[data.index(b"_") + 1:]
for off in re.findall(rb'Name="(?:connectivity|offsets|types)"[^>]*offset="(\d+)"', head):
    o = int(off)
    n = struct.unpack_from("=Q", data, o)[0]
    at = o + 8 * (3 + n)
    for size in struct.unpack_from(f"={n}Q", data, o + 24):
        sys.stdout.buffer.write(zlib.decompress(data[at:at + size]))
        at += size
PY
}
c1=$(cells "$tmp/e1/result.vtu" | md5sum)
for np in 2 3; do
  if [ "$c1" != "$(: | md5sum)" ] && [ "$(cells "$tmp/e$np/result.vtu" | md5sum)" = "$c1" ]; then
    echo "ok   result.vtu cells identical on 1 and $np processes"
  else echo "FAIL: result.vtu cells differ between 1 and $np processes"; fail=1; fi
done
grep -q "distributed over 2 processes" "$tmp/e2.log" || { echo "FAIL: no distribution line"; fail=1; }
# The communication per step (docs/cluster.md): without bond breaking, two exchange rounds with
# the one neighbour, 64 B per halo point (6 DOFs + θ, θb), one reduction.
cat > "$tmp/comm.yaml" <<'YAML'
material: {E: 200.0e9, nu: 0.3, rho: 7850.0}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 40, ny: 40}
  thickness: 0.01
  clamped: [left]
initial_velocity:
  - {velocity: [0, 0, 1.0]}
solver: {type: explicit, dt: 1.0e-8, end_time: 2.0e-6, energy_every: 1000000}
output: {plots: false, vtu: false}
YAML
run 2 "$tmp/comm.yaml" -o "$tmp/comm" 2>"$tmp/comm.log" || { echo "FAIL: comm plate on 2"; cat "$tmp/comm.log"; fail=1; }
python3 - "$tmp/comm.log" <<'PY' || fail=1
import re, sys
m = re.search(r"communication per step of rank 0 \((\d+) owned \+ (\d+) halo points\): ([0-9.]+) "
              r"exchange rounds, ([0-9.]+) messages, ([0-9.]+) kB sent, ([0-9.]+) reductions",
              open(sys.argv[1]).read())
if not m:
    print("FAIL: no communication line"); sys.exit(1)
halo, rounds, kb, red = int(m.group(2)), float(m.group(3)), float(m.group(5)), float(m.group(6))
ok = 2.0 <= rounds <= 2.1 and abs(kb - 0.064 * halo) <= 0.05 * 0.064 * halo and 1.0 <= red <= 1.1
print(("ok  " if ok else "FAIL") + f" communication per step: {rounds} rounds, {kb} kB for {halo} "
      f"halo points (64 B each: {0.064 * halo:.1f} kB), {red} reductions")
sys.exit(0 if ok else 1)
PY
# Restart across process counts: half on 2 processes, the rest on 1.
run 2 "$tmp/explicit.yaml" -o "$tmp/r" --set solver.end_time=3.44e-4 2>/dev/null || { echo "FAIL: first half"; fail=1; }
run 1 "$tmp/explicit.yaml" -o "$tmp/r" --restart "$tmp/r/checkpoint.bin" 2>/dev/null || { echo "FAIL: restart"; fail=1; }
for f in points.csv result.vtu result.pvd; do
  if cmp -s "$tmp/e1/$f" "$tmp/r/$f"; then echo "ok   $f identical after 2 → 1 process restart"
  else echo "FAIL: $f differs after the 2 → 1 process restart"; fail=1; fi
done

# The shear correction (model.shear_correction): its curvature fits K and their adjoints λ of the
# halo owners come from their processes. The explicit plate (with breaking) on 1 and 2
# processes: the same bits (measured 0 difference on 1, 2 and 3).
for np in 1 2; do
  run $np "$tmp/explicit.yaml" -o "$tmp/sc$np" --set model.shear_correction=true \
      --set model.shear_stabilization=0 --set solver.end_time=3.0e-4 2>"$tmp/sc$np.log" ||
    { echo "FAIL: shear correction on $np"; cat "$tmp/sc$np.log"; exit 1; }
done
if cmp -s "$tmp/sc1/points.csv" "$tmp/sc2/points.csv"; then
  echo "ok   shear correction: points.csv identical on 1 and 2 processes"
else
  echo "FAIL: shear correction: 1 and 2 processes differ"
  compare "$tmp/sc1/points.csv" "$tmp/sc2/points.csv" 1e-10 1e-10 1e-10; fail=1
fi

# Two separate plates, one turned out of the xy-plane: each process holds one of them, so on
# its own it would see a flat model (or a planar one) and take that kernel path, with other
# round-off than the whole model's stored frames. The paths are agreed over the processes
# (ShellModel::choose_kernel_paths): the same bits on 1 and 2.
cat > "$tmp/two.yaml" <<'YAML'
material: {E: 200.0e9, nu: 0.3, rho: 7850.0}
parts:
  - name: a
    geometry: {type: plate, length: 0.2, width: 0.1, nx: 20, ny: 10}
    thickness: 0.01
    clamped: [left]
  - name: b
    geometry: {type: plate, length: 0.2, width: 0.1, nx: 20, ny: 10, origin: [0.5, 0, 0],
               axis2: [0, 0.6, 0.8]}
    thickness: 0.02
    clamped: [right]
initial_velocity:
  - {velocity: [0, 0, 1.0]}
solver: {type: explicit, end_time: 2.0e-5}
output: {plots: false, vtu: false}
YAML
for np in 1 2; do
  run $np "$tmp/two.yaml" -o "$tmp/t$np" 2>"$tmp/t$np.log" || { echo "FAIL: two plates on $np"; cat "$tmp/t$np.log"; exit 1; }
  # The seed's formulation too (its one-coefficient fast paths are agreed over the processes).
  run $np "$tmp/two.yaml" -o "$tmp/ts$np" --set model.formulation=seed 2>"$tmp/ts$np.log" || { echo "FAIL: two plates (seed) on $np"; cat "$tmp/ts$np.log"; exit 1; }
done
if grep -q "rank 0: 240 owned + 0 halo" "$tmp/t2.log" && cmp -s "$tmp/t1/points.csv" "$tmp/t2/points.csv"; then
  echo "ok   two plates, one per process: points.csv identical on 1 and 2 processes"
else
  echo "FAIL: two plates, one per process: 1 and 2 processes differ (or not one plate each)"
  compare "$tmp/t1/points.csv" "$tmp/t2/points.csv" 1e-10 1e-10 1e-10; grep distributed "$tmp/t2.log"; fail=1
fi
if cmp -s "$tmp/ts1/points.csv" "$tmp/ts2/points.csv"; then
  echo "ok   two plates, seed formulation: points.csv identical on 1 and 2 processes"
else
  echo "FAIL: two plates, seed formulation: 1 and 2 processes differ"; fail=1
fi

for np in 1 2; do
  run $np "$tmp/adr.yaml" -o "$tmp/a$np" 2>"$tmp/a$np.log" || { echo "FAIL: adr on $np"; cat "$tmp/a$np.log"; exit 1; }
done
echo -n "adr 1 vs 2 processes: "; compare "$tmp/a1/points.csv" "$tmp/a2/points.csv" 1e-4 1e-4 1e-4 || fail=1

# Built without PETSc, implicit is refused too (with it: mpi_implicit.sh).
refused="quasi_static"
[ "$petsc" = petsc ] || refused="quasi_static implicit"
for s in $refused; do
  out=$(run 2 "$tmp/adr.yaml" -o "$tmp/bad" --set solver.type=$s 2>&1) && { echo "FAIL: $s on 2 accepted"; fail=1; }
  case "$out" in *"solver.type"*"not distributed yet"*) echo "ok   $s on 2 processes refused" ;;
    *) echo "FAIL: $s message: $out"; fail=1 ;; esac
done
# An error that follows a global reduction (here the unstable time step, after the stable-step
# estimate) is the same on every process: reported once, without a rank, and the run fails.
out=$(run 2 "$tmp/explicit.yaml" -o "$tmp/bad" --set solver.dt=1e-3 2>&1) && { echo "FAIL: unstable dt accepted"; fail=1; }
n=$(grep -c "exceeds the stable estimate" <<<"$out")
if [ "$n" = 1 ] && ! grep -q "error (rank" <<<"$out"; then echo "ok   unstable dt on 2 processes reported once"
else echo "FAIL: unstable dt reported $n times: $out"; fail=1; fi
[ $fail -eq 0 ] && echo "mpi compare: all passed"
exit $fail
