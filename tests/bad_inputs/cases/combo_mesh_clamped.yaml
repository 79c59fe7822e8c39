# expect-rc: 2
# expect: shell.clamped
# expect: clamped_groups
# cmd: check
# copy: tests/data/rect_4x3_quads.msh
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: mesh, file: rect_4x3_quads.msh, points: nodes}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: pressure, value: 1.0e3}
constraints:
  - {set: left, dofs: all}
output: {plots: false}
