#!/usr/bin/env bash
# tools/convert_mesh.py: an Abaqus plate (tests/data/plate_6x6.inp) converted to MSH 4.1 keeps its
# node and element numbers and its sets; pdshell check reads it (point counts, the sets' sizes as
# fixed DOFs). Bad inputs exit non-zero with a message. Skipped (77) without meshio.
set -u
exe="$1" src="$2"
py=/usr/bin/python3
conv="$src/tools/convert_mesh.py"
"$py" -c "import meshio" 2>/dev/null || { echo "meshio is not importable: skipped"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
expect() {  # name, file, fragment
  if grep -qF -- "$3" "$2"; then echo "ok   $1: $3"; else echo "FAIL $1: no '$3' in:"; cat "$2"; fail=1; fi
}
"$py" "$conv" "$src/tests/data/plate_6x6.inp" "$tmp/plate.msh" > "$tmp/conv.txt" 2>&1 ||
  { echo "FAIL: conversion"; cat "$tmp/conv.txt"; exit 1; }
expect convert "$tmp/conv.txt" "49 nodes, 36 surface elements; groups: CLAMP (2D), PLATE (2D), TIP (nodes)"
case_file() {  # points, constraints...
  printf 'material: {E: 200.0e9, nu: 0.3}\nshell:\n  name: plate\n  thickness: 0.01\n'
  printf '  geometry: {type: mesh, file: plate.msh, points: %s, clamped_groups: [CLAMP]}\n' "$1"
  shift
  printf 'constraints:\n'
  for c in "$@"; do printf '  - %s\n' "$c"; done
}
# One point per node: the 7 nodes of row y = 0 are clamped; TIP's material points are its other 6.
case_file nodes "{set: TIP, dofs: [ux]}" > "$tmp/nodes.yaml"
"$exe" check "$tmp/nodes.yaml" > "$tmp/nodes.txt" 2>&1 || { echo "FAIL: check nodes"; fail=1; }
expect nodes "$tmp/nodes.txt" "points: 42 material, 7 fictitious"
expect nodes "$tmp/nodes.txt" "(48 fixed)"
case_file nodes "{set: plate.PLATE, dofs: [uz]}" "{nodes: [1049, 1001], dofs: [rx]}" > "$tmp/ids.yaml"
"$exe" check "$tmp/ids.yaml" > "$tmp/ids.txt" 2>&1 || { echo "FAIL: check ids"; fail=1; }
expect ids "$tmp/ids.txt" "(85 fixed)"  # 42 clamped + 42 uz + node 1049's rx (1001 is clamped)
# One point per element: the 6 CLAMP elements are clamped; TIP's edge has the 5 others of x = 0.6.
case_file elements "{set: plate.TIP, dofs: [ux]}" "{elements: [136], dofs: [uy]}" > "$tmp/el.yaml"
"$exe" check "$tmp/el.yaml" > "$tmp/el.txt" 2>&1 || { echo "FAIL: check elements"; fail=1; }
expect elements "$tmp/el.txt" "points: 30 material, 6 fictitious"
expect elements "$tmp/el.txt" "(42 fixed)"
# --scale
"$py" "$conv" "$src/tests/data/plate_6x6.inp" "$tmp/plate.msh" --scale 0.5 > /dev/null 2>&1
"$exe" check "$tmp/el.yaml" > "$tmp/scaled.txt" 2>&1
expect scale "$tmp/scaled.txt" "spacing 0.05 m"

bad() {  # name, fragment, input file
  out=$("$py" "$conv" "$3" "$tmp/bad.msh" 2>&1); rc=$?
  if [ $rc -eq 0 ]; then echo "FAIL $1: exit 0"; fail=1; return; fi
  case "$out" in *"$2"*) echo "ok   $1 (rc $rc): $out" ;;
    *) echo "FAIL $1: message lacks '$2': $out"; fail=1 ;; esac
}
bad missing "no such file" "$tmp/none.inp"
printf '*NODE\n1, 0, 0, 0\n' > "$tmp/mesh.stl"
bad format "unknown mesh format" "$tmp/mesh.stl"
nodes='*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 1, 0\n4, 0, 1, 0\n5, 0, 0, 1\n6, 1, 0, 1\n7, 1, 1, 1\n8, 0, 1, 1\n'
printf "$nodes*ELEMENT, TYPE=C3D8\n1, 1, 2, 3, 4, 5, 6, 7, 8\n" > "$tmp/brick.inp"
bad volume "'hexahedron' elements: not a surface element type" "$tmp/brick.inp"
printf "$nodes*ELEMENT, TYPE=T3D2\n1, 1, 2\n" > "$tmp/truss.inp"
bad no-2d "no 2D elements" "$tmp/truss.inp"
printf "$nodes*ELEMENT, TYPE=S4R\n1, 1, 2, 3, 9\n" > "$tmp/broken.inp"
bad broken "cannot read the mesh" "$tmp/broken.inp"
[ -e "$tmp/bad.msh" ] && { echo "FAIL: a failed conversion wrote its output"; fail=1; }
[ $fail -eq 0 ] && echo "convert_mesh: all passed"
exit $fail
