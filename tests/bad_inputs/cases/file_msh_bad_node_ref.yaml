# note: an element refers to a node that does not exist
# expect-rc: 2
# expect: shell.geometry.file
# expect: msh_bad_node_ref.msh
# expect: node 999
# cmd: check
# copy: tests/bad_inputs/data/msh_bad_node_ref.msh
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: mesh, file: msh_bad_node_ref.msh, points: nodes}
  thickness: 0.1
loads:
  - {type: pressure, value: 1.0e3}
constraints:
  - {set: left, dofs: all}
output: {plots: false}
