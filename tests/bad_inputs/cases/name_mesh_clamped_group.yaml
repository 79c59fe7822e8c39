# note: the message should name the key the user wrote (clamped_groups)
# expect-rc: 2
# expect: shell.geometry
# expect: clamped_groups
# expect: nope
# cmd: check
# copy: tests/data/rect_4x3_quads.msh
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: mesh, file: rect_4x3_quads.msh, clamped_groups: [nope]}
  thickness: 0.1
loads:
  - {type: pressure, value: 1.0e3}
output: {plots: false}
