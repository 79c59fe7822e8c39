# expect-rc: 2
# expect: contact.0.normal
# expect: must not be zero
# cmd: check
material: {E: 200.0e9, nu: 0.3, rho: 7850.0}
shell:
  geometry: {type: plate, length: 0.1, width: 0.1, nx: 10, ny: 10}
  thickness: 0.01
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
contact:
  - {type: plane, point: [0, 0, -0.01], normal: [0, 0, 0]}
solver: {type: explicit, end_time: 2.0e-5, checkpoint_every: 5, progress_interval: 0}
output: {plots: false}
