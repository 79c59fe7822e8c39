#!/usr/bin/env bash
# Reliability of the command (docs/reliability.md): no shell ever runs user text; an output set
# is all or nothing (a failed run leaves the previous complete DIR as it was, and no staging
# folder); a corrupt or foreign checkpoint is refused; restarting a finished run changes nothing.
set -u
exe="$1"
case "$exe" in /*) ;; *) exe="$PWD/$exe" ;; esac
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
export OMP_NUM_THREADS=1
fail=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fail=1; }
cat > plate.yaml <<'YAML'
material: {E: 200.0e9, nu: 0.3, rho: 7850.0}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
YAML

# 1. Quotes in the case name and the output folder reach the plot scripts as plain arguments.
"$exe" run plate.yaml -o "o'; touch PWNED1; echo '" --set "name=x'; touch PWNED2; echo '\"" \
  > inj.log 2>&1 || bad "run with quotes in the name failed: $(tail -3 inj.log)"
if ls PWNED* > /dev/null 2>&1; then bad "a shell ran user text"; else ok "no shell runs user text"; fi
[ -s "o'; touch PWNED1; echo '/points.csv" ] && ok "results in the quoted folder" || bad "no results in the quoted folder"

# 2. A failed run leaves the previous complete result set untouched, and no DIR.partial.
"$exe" run plate.yaml -o res > /dev/null 2>&1 || bad "first run failed"
before=$(cd res && find . -type f | sort | xargs md5sum)
if "$exe" run plate.yaml -o res --set solver.type=adr solver.max_iterations=5 > fail.log 2>&1; then
  bad "an unconverged ADR run exited 0"
fi
after=$(cd res && find . -type f | sort | xargs md5sum)
[ "$before" = "$after" ] && ok "failed run left the previous results as they were" || bad "failed run changed res/"
[ -e res.partial ] && bad "failed run left res.partial" || ok "no staging folder left"
# A completed run replaces the whole set (no file of the old one survives).
touch res/stale.txt
"$exe" run plate.yaml -o res --set output.plots=false > /dev/null 2>&1 || bad "second run failed"
[ -e res/stale.txt ] && bad "old files mixed into the new set" || ok "a new set replaces the old one whole"
[ -e res/uz.png ] && bad "a plot of the previous set survived" || ok "no plot of the previous set"

# 3. An output folder that cannot be made fails before the solve.
touch afile
out=$("$exe" run plate.yaml -o afile/sub 2>&1); rc=$?
case "$rc:$out" in 2:*"cannot create the output folder"*) ok "unusable output folder refused (rc 2)" ;;
  *) bad "unusable output folder: rc $rc: $out" ;; esac
case "$out" in *"solving with"*) bad "unusable output folder found only after solving" ;; esac

# 4. Checkpoints: corrupt and foreign ones refused; a finished run's restart is a no-op.
cat > dyn.yaml <<'YAML'
material: {E: 200.0e9, nu: 0.3, rho: 7850.0}
shell:
  geometry: {type: plate, length: 0.12, width: 0.12, nx: 12, ny: 12}
  thickness: 0.01
  clamped: [left]
initial_velocity:
  - {box: [[0.06, -1, -1], [1, 1, 1]], velocity: [0, 0, 20.0]}
solver: {type: explicit, end_time: 4.0e-4, output_every: 60, checkpoint_every: 50}
output: {plots: false}
YAML
"$exe" run dyn.yaml -o dyn > /dev/null 2>&1 || bad "explicit run failed"
/usr/bin/python3 - <<'PY'
b = bytearray(open("dyn/checkpoint.bin", "rb").read())
b[len(b) // 2] ^= 0x10
open("flipped.bin", "wb").write(b)
PY
out=$("$exe" run dyn.yaml -o d2 --restart flipped.bin 2>&1); rc=$?
case "$rc:$out" in 2:*"flipped.bin"*"checksum"*) ok "a flipped bit is refused" ;; *) bad "flipped bit: rc $rc: $out" ;; esac
out=$("$exe" run dyn.yaml -o d3 --restart dyn/checkpoint.bin --set material.E=100.0e9 2>&1); rc=$?
case "$rc:$out" in 2:*"another model"*"material"*) ok "another E is refused, naming the material" ;;
  *) bad "another E: rc $rc: $out" ;; esac
before=$(cd dyn && find . -type f | sort | xargs md5sum)
out=$("$exe" run dyn.yaml -o dyn --restart dyn/checkpoint.bin 2>&1); rc=$?
after=$(cd dyn && find . -type f | sort | xargs md5sum)
case "$rc:$out" in 0:*"nothing to do"*) ok "restart of a finished run: nothing to do" ;; *) bad "finished restart: rc $rc: $out" ;; esac
[ "$before" = "$after" ] && ok "restart of a finished run changed nothing" || bad "restart of a finished run changed dyn/"
[ -e dyn.partial ] && bad "no-op restart left dyn.partial" || ok "no staging folder after the no-op"
out=$("$exe" run dyn.yaml -o dyn --restart dyn/checkpoint.bin --set solver.end_time=2.0e-4 2>&1); rc=$?
case "$rc:$out" in 2:*"solver.end_time"*"past end_time"*) ok "a checkpoint past end_time is refused" ;;
  *) bad "checkpoint past end_time: rc $rc: $out" ;; esac

# 5. A killed explicit run keeps its checkpoint in DIR.partial; DIR keeps the previous set.
"$exe" run dyn.yaml -o kill --set solver.end_time=1.0 solver.checkpoint_every=20 solver.output_every=1000000 > kill.log 2>&1 &
pid=$!
for _ in $(seq 1 100); do [ -s kill.partial/checkpoint.bin ] && break; sleep 0.1; done
kill -9 "$pid" 2> /dev/null; wait "$pid" 2> /dev/null
[ -e kill ] && bad "a killed run left kill/" || ok "a killed run left no result folder"
[ -s kill.partial/checkpoint.bin ] && ok "its checkpoint is in kill.partial/" || bad "no checkpoint in kill.partial/"
[ $fail -eq 0 ] && echo "cli reliability: all passed"
exit $fail
