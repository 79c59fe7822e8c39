# expect-rc: 2
# expect: shell.geometry.file
# expect: mesh.msh
# expect: empty
# cmd: check
# setup: mesh_empty
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: mesh, file: mesh.msh, points: nodes}
  thickness: 0.1
loads:
  - {type: pressure, value: 1.0e3}
constraints:
  - {set: left, dofs: all}
output: {plots: false}
