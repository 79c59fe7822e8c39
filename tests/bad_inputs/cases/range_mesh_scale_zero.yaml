# expect-rc: 2
# expect: shell.geometry.scale
# expect: must be positive
# cmd: check
# copy: tests/data/rect_4x3_quads.msh
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: mesh, file: rect_4x3_quads.msh, points: nodes, scale: 0}
  thickness: 0.1
loads:
  - {type: pressure, value: 1.0e3}
constraints:
  - {set: left, dofs: all}
output: {plots: false}
