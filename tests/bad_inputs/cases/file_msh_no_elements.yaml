# note: no $Elements section
# expect-rc: 2
# expect: shell.geometry.file
# expect: msh_no_elements.msh
# expect: $Elements
# cmd: check
# copy: tests/bad_inputs/data/msh_no_elements.msh
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: mesh, file: msh_no_elements.msh, points: nodes}
  thickness: 0.1
loads:
  - {type: pressure, value: 1.0e3}
constraints:
  - {set: left, dofs: all}
output: {plots: false}
