#!/usr/bin/env bash
# An explicit run stopped half way (a shorter end_time) and continued with --restart from its
# checkpoint ends bit for bit where the uninterrupted run ends: points.csv, result.vtu,
# energy.csv, result.pvd, the last frame and the final checkpoint are byte-identical.
set -u
exe="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
cat > "$tmp/case.yaml" <<'YAML'
material: {E: 200.0e9, nu: 0.3, rho: 7850.0, Gc: 0.2}
shell:
  geometry: {type: plate, length: 0.12, width: 0.12, nx: 12, ny: 12}
  thickness: 0.01
  clamped: [left]
initial_velocity:
  - {box: [[0.06, -1, -1], [1, 1, 1]], velocity: [0, 0, 20.0]}
loads:
  - {type: gravity, acceleration: [0, 0, -9.81]}
solver: {type: explicit, end_time: 8.0e-4, output_every: 60, energy_every: 7,
         checkpoint_every: 50, damping: 200.0}
output: {plots: false}
YAML
export OMP_NUM_THREADS=1
"$exe" run "$tmp/case.yaml" -o "$tmp/full" 2>/dev/null || { echo "FAIL: full run"; exit 1; }
"$exe" run "$tmp/case.yaml" -o "$tmp/part" --set solver.end_time=3.44e-4 2>/dev/null \
  || { echo "FAIL: first half"; exit 1; }
log=$("$exe" run "$tmp/case.yaml" -o "$tmp/part" --restart "$tmp/part/checkpoint.bin" 2>&1) \
  || { echo "FAIL: restart: $log"; exit 1; }
case "$log" in *"restarting from"*) ;; *) echo "FAIL: no restart message: $log"; fail=1 ;; esac
last=$(ls "$tmp/full/series" | tail -1)
for f in points.csv result.vtu energy.csv result.pvd checkpoint.bin "series/$last"; do
  if cmp -s "$tmp/full/$f" "$tmp/part/$f"; then echo "ok   $f identical"
  else echo "FAIL: $f differs after the restart"; fail=1; fi
done
# A checkpoint of another model is refused, naming the file.
out=$("$exe" run "$tmp/case.yaml" -o "$tmp/other" --set shell.geometry.nx=10 \
      --restart "$tmp/full/checkpoint.bin" 2>&1) && { echo "FAIL: foreign checkpoint accepted"; fail=1; }
case "$out" in *"checkpoint.bin"*"another model"*) echo "ok   foreign checkpoint refused" ;;
  *) echo "FAIL: foreign checkpoint message: $out"; fail=1 ;; esac
# An unstable user dt is refused, naming solver.dt.
out=$("$exe" run "$tmp/case.yaml" -o "$tmp/dt" --set solver.dt=1.0e-5 2>&1) && { echo "FAIL: dt accepted"; fail=1; }
case "$out" in *"solver.dt"*"exceeds the stable estimate"*) echo "ok   unstable dt refused" ;;
  *) echo "FAIL: dt message: $out"; fail=1 ;; esac
[ $fail -eq 0 ] && echo "cli restart: all passed"
exit $fail
