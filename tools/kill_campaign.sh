#!/usr/bin/env bash
# tools/kill_campaign.sh [N] [PDSHELL]: kill -9 pdshell runs at random moments, N times (default
# 20), and check what docs/reliability.md promises:
#   - the output folder DIR holds the previous complete result set (byte-identical) or nothing;
#     no file in it is truncated or from another run;
#   - an explicit run killed after a checkpoint continues from DIR.partial/checkpoint.bin and
#     ends byte-identical to an uninterrupted run (points.csv, result.vtu, energy.csv, the
#     final checkpoint).
# Prints one line per kill and "N passed, M failed"; exits 1 if any failed.
set -u
n="${1:-20}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="${2:-$here/build/app/pdshell}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
export OMP_NUM_THREADS=1
cat > static.yaml <<'YAML'
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 60, ny: 60}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
YAML
cat > dyn.yaml <<'YAML'
material: {E: 200.0e9, nu: 0.3, rho: 7850.0}
shell:
  geometry: {type: plate, length: 0.12, width: 0.12, nx: 30, ny: 30}
  thickness: 0.01
  clamped: [left]
initial_velocity:
  - {box: [[0.06, -1, -1], [1, 1, 1]], velocity: [0, 0, 20.0]}
solver: {type: explicit, end_time: 5.0e-3, output_every: 100, energy_every: 10,
         checkpoint_every: 40}
output: {plots: false}
YAML
"$exe" run dyn.yaml -o ref > /dev/null 2>&1 || { echo "reference run failed"; exit 1; }
"$exe" run static.yaml -o sref --set output.plots=false > /dev/null 2>&1 || { echo "static reference failed"; exit 1; }
sums() { (cd "$1" 2> /dev/null && find . -type f | sort | xargs md5sum); }
pass=0 failn=0 static_mid=0 restarted=0 rerun=0
for k in $(seq 1 "$n"); do
  rm -rf d d.partial s s.partial
  # A static run into a folder with an earlier complete set, killed at a random moment.
  cp -r sref s
  before=$(sums s)
  "$exe" run static.yaml -o s --set output.plots=false shell.geometry.nx=80 shell.geometry.ny=80 > /dev/null 2>&1 &
  pid=$!
  sleep "0.$((RANDOM % 10))$((RANDOM % 10))"
  kill -9 "$pid" 2> /dev/null; wait "$pid" 2> /dev/null
  after=$(sums s)
  [ "$after" = "$before" ] && static_mid=$((static_mid + 1))
  ok=1 why=""
  if [ "$after" != "$before" ]; then
    # The run may have completed before the kill: then s is the new complete set.
    if [ ! -s s/summary.json ] || [ -e s.partial ]; then ok=0; why="static: s/ is neither the old nor a complete new set"; fi
  fi
  # An explicit run killed at a random moment, then continued from its checkpoint.
  "$exe" run dyn.yaml -o d > /dev/null 2>&1 &
  pid=$!
  sleep "$((RANDOM % 3)).$((RANDOM % 10))"
  kill -9 "$pid" 2> /dev/null; wait "$pid" 2> /dev/null
  if [ -e d ] && [ -e d.partial ]; then ok=0; why="$why explicit: both d/ and d.partial/"; fi
  if [ ! -e d ]; then
    if [ -s d.partial/checkpoint.bin ]; then
      restarted=$((restarted + 1))
      "$exe" run dyn.yaml -o d --restart d.partial/checkpoint.bin > restart.log 2>&1 || { ok=0; why="$why restart failed: $(tail -1 restart.log)"; }
    else
      rerun=$((rerun + 1))
      "$exe" run dyn.yaml -o d > /dev/null 2>&1 || { ok=0; why="$why rerun failed"; }
    fi
  fi
  for f in points.csv result.vtu energy.csv checkpoint.bin result.pvd; do
    cmp -s "ref/$f" "d/$f" || { ok=0; why="$why d/$f differs"; }
  done
  if [ $ok -eq 1 ]; then pass=$((pass + 1)); echo "ok   kill $k"; else failn=$((failn + 1)); echo "FAIL kill $k:$why"; fi
done
echo "static runs killed before completing: $static_mid of $n (the old set kept); explicit runs killed: $((restarted + rerun)) of $n, $restarted continued from DIR.partial/checkpoint.bin, $rerun before a first checkpoint (run again)"
echo "$pass passed, $failn failed"
[ $failn -eq 0 ]
