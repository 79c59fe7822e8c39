#!/usr/bin/env bash
# The engineering outputs of a run: stress resultants in points.csv, support reactions in
# summary.json (balancing the applied loads) and history.csv, probes.csv for static,
# quasi-static and explicit runs, the explicit summary (dt, energies) and `check`'s explicit
# estimate. Needs /usr/bin/python3 (json and csv only).
set -u
exe="$1"
py=/usr/bin/python3
[ -x "$py" ] || { echo "SKIP: /usr/bin/python3 not found"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
export OMP_NUM_THREADS=1
cat > "$tmp/static.yaml" <<'YAML'
material: {E: 200.0e9, nu: 0.3, rho: 7850.0, Gc: 5.0e4}
shell:
  geometry: {type: plate, length: 0.2, width: 0.2, nx: 16, ny: 16}
  thickness: 0.01
  clamped: [left]
  supports: [{edge: right, dofs: [uz]}]
loads:
  - {type: pressure, value: 1.0e5}
  - {type: edge_load, edge: top, force_per_length: [1.0e4, 0, 0]}
constraints:
  - {at: [0.1, 0.1, 0], dofs: [uy]}
solver: {type: implicit}
output:
  plots: false
  probes:
    - {name: centre, at: [0.095, 0.095, 0]}
    - {name: right_edge, set: right}
YAML
"$exe" run "$tmp/static.yaml" -o "$tmp/s" 2>"$tmp/s.log" || { echo "FAIL: static run"; cat "$tmp/s.log"; exit 1; }
grep -q "reactions: shell.left" "$tmp/s.log" && grep -q "summary: max |u|" "$tmp/s.log" \
  && echo "ok   static run prints reactions and a summary" \
  || { echo "FAIL: no reactions/summary on screen"; fail=1; }
"$py" - "$tmp/s" <<'PY' || fail=1
import csv, json, math, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
r = s["reactions"]
names = sorted(r)
assert names == ["applied", "constraints.0", "shell.left", "shell.right"], names
for a in range(3):
    tot = sum(r[k]["force"][a] for k in r)
    scale = math.hypot(*r["applied"]["force"])
    assert abs(tot) <= 1e-7 * scale, ("force balance", a, tot)
    mt = sum(r[k]["moment"][a] for k in r)
    assert abs(mt) <= 1e-6 * math.hypot(*r["applied"]["moment"]), ("moment balance", a, mt)
# The pressure load 1e5 Pa x 0.04 m^2 = 4000 N along -z... along +z (the normal), held by the
# clamp and the simple support.
assert abs(r["applied"]["force"][2] - 4000.0) < 1e-6, r["applied"]
assert r["shell.left"]["force"][2] < 0 and r["shell.right"]["force"][2] < 0
rows = list(csv.DictReader(open(d + "/points.csv")))
for col in ["x", "ux", "rz", "damage", "N11", "N22", "N12", "M11", "M22", "M12", "Q1", "Q2",
            "vm_top", "vm_bottom"]:
    assert col in rows[0], col
assert all(math.isfinite(float(x["M11"])) for x in rows)
p = list(csv.DictReader(open(d + "/probes.csv")))
assert len(p) == 1 and "centre.uz" in p[0] and "right_edge.rz" in p[0], p
centre = min(rows, key=lambda x: (float(x["x"]) - 0.095) ** 2 + (float(x["y"]) - 0.095) ** 2)
assert float(p[0]["centre.uz"]) == float(centre["uz"]), (p[0]["centre.uz"], centre["uz"])
print("ok   static: reactions balance the loads, resultant columns, probes.csv")
PY
# Quasi-static: the supports' reactions per step in history.csv, probes per step.
"$exe" run "$tmp/static.yaml" -o "$tmp/q" --set solver.type=quasi_static --set solver.steps=4 \
  2>"$tmp/q.log" || { echo "FAIL: quasi-static run"; cat "$tmp/q.log"; exit 1; }
grep -q "ETA" "$tmp/q.log" && echo "ok   quasi-static progress has an ETA" \
  || { echo "FAIL: no ETA in the quasi-static progress"; fail=1; }
"$py" - "$tmp/q" <<'PY' || fail=1
import csv, sys
d = sys.argv[1]
h = list(csv.DictReader(open(d + "/history.csv")))
assert len(h) == 4, len(h)
for col in ["step", "factor", "new_broken", "shell.left.Fz", "shell.right.Mx", "applied.Fz"]:
    assert col in h[0], col
for row in h:
    tot = sum(float(row[k + ".Fz"]) for k in ["shell.left", "shell.right", "constraints.0", "applied"])
    assert abs(tot) <= 1e-7 * abs(float(row["applied.Fz"])), tot
assert abs(float(h[-1]["applied.Fz"]) - 4000.0) < 1e-6
p = list(csv.DictReader(open(d + "/probes.csv")))
assert [int(float(x["step"])) for x in p] == [1, 2, 3, 4], p
assert abs(float(p[1]["centre.uz"]) - 0.5 * float(p[3]["centre.uz"])) < 1e-9 * abs(float(p[3]["centre.uz"]))
print("ok   quasi-static: reactions per step balance, probes per step (linear in the factor)")
PY
# Explicit: probes every 5 steps, the summary's dt and energies, check's estimate.
cat > "$tmp/explicit.yaml" <<'YAML'
material: {E: 200.0e9, nu: 0.3, rho: 7850.0}
shell:
  geometry: {type: plate, length: 0.12, width: 0.12, nx: 12, ny: 12}
  thickness: 0.01
  clamped: [left]
loads:
  - {type: pressure, value: 1.0e4}
solver: {type: explicit, end_time: 8.0e-5, dt: 8.0e-7}
output: {plots: false, vtu: false, probe_every: 5, probes: [{name: tip, at: [0.12, 0.06, 0]}]}
YAML
out=$("$exe" check "$tmp/explicit.yaml" 2>&1) || { echo "FAIL: check explicit: $out"; fail=1; }
case "$out" in *"explicit: stable step"*"dt 8e-07 s (user), 100 steps"*) echo "ok   check prints the explicit step and count" ;;
  *) echo "FAIL: check's explicit line: $out"; fail=1 ;; esac
"$exe" run "$tmp/explicit.yaml" -o "$tmp/e" 2>"$tmp/e.log" || { echo "FAIL: explicit run"; cat "$tmp/e.log"; exit 1; }
"$py" - "$tmp/e" <<'PY' || fail=1
import csv, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
assert "final_residual" not in s and s["steps"] == 100 and s["dt"] == 8e-7, s
assert abs(s["end_time"] - 8e-5) < 1e-15 and "energy" in s and s["energy"]["external_work"] != 0
assert "shell.left" in s["reactions"], s["reactions"]
p = list(csv.DictReader(open(d + "/probes.csv")))
assert [int(float(x["step"])) for x in p] == list(range(0, 101, 5)), [x["step"] for x in p]
assert float(p[0]["tip.uz"]) == 0.0 and float(p[-1]["tip.uz"]) != 0.0
e = list(csv.DictReader(open(d + "/energy.csv")))
assert "shell.left.Fz" in e[0] and "shell.left.My" in e[0], list(e[0])
# At t = 0 nothing has reached the clamp yet (q = 0: no internal force, no load on the layers).
assert float(e[0]["shell.left.Fz"]) == 0.0 and float(e[-1]["shell.left.Fz"]) != 0.0
assert abs(float(e[-1]["shell.left.Fz"]) - s["reactions"]["shell.left"]["force"][2]) <= 1e-9 * abs(float(e[-1]["shell.left.Fz"]))
print("ok   explicit: summary with dt and energies, probes every 5 steps, reactions in energy.csv")
PY
# A bad probe is refused before the run, naming the key.
out=$("$exe" check "$tmp/explicit.yaml" --set 'output.probes=[{name: a, set: nowhere}]' 2>&1) \
  && { echo "FAIL: probe with an unknown set accepted"; fail=1; }
case "$out" in *"output.probes.0"*) echo "ok   bad probe refused: ${out##*error: }" ;;
  *) echo "FAIL: bad probe message: $out"; fail=1 ;; esac
exit $fail
