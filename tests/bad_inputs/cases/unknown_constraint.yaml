# note: dofs misspelt as dof: only dof is unknown here, set is not
# expect-rc: 2
# expect: constraints.0.dofs
# expect: missing
# expect: dof
# reject: here: set
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.1
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
constraints:
  - {set: left, dof: [ux, uy, uz, rx, ry, rz]}
output: {plots: false}
