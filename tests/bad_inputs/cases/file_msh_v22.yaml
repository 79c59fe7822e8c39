# note: an MSH 4.1 file labelled 2.2 (MSH 2 has no $Entities) names the line
# expect-rc: 2
# expect: shell.geometry.file
# expect: msh_v22.msh:12
# expect: MSH 2 file
# cmd: check
# copy: tests/bad_inputs/data/msh_v22.msh
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: mesh, file: msh_v22.msh, points: nodes}
  thickness: 0.1
loads:
  - {type: pressure, value: 1.0e3}
constraints:
  - {set: left, dofs: all}
output: {plots: false}
