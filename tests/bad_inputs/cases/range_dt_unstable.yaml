# note: every error names the file: this one names only solver.dt
# expect-rc: 2
# expect: range_dt_unstable.yaml: solver.dt
# expect: exceeds the stable estimate
# cmd: run
material: {E: 200.0e9, nu: 0.3, rho: 7850.0}
shell:
  geometry: {type: plate, length: 0.1, width: 0.1, nx: 10, ny: 10}
  thickness: 0.01
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
solver: {type: explicit, end_time: 2.0e-5, dt: 1.0e-5, progress_interval: 0}
output: {plots: false}
