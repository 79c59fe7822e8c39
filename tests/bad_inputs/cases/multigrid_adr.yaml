# expect-rc: 2
# expect: solver.preconditioner
# expect: multigrid is for solver.type implicit
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
output: {plots: false}
solver: {type: adr, preconditioner: multigrid}
