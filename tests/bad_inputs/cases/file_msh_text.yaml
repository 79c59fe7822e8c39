# note: a text file that is not a mesh
# expect-rc: 2
# expect: shell.geometry.file
# expect: msh_text.msh
# expect: not a Gmsh MSH file
# cmd: check
# copy: tests/bad_inputs/data/msh_text.msh
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: mesh, file: msh_text.msh, points: nodes}
  thickness: 0.1
loads:
  - {type: pressure, value: 1.0e3}
constraints:
  - {set: left, dofs: all}
output: {plots: false}
