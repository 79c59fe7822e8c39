# note: nx = ny = 1e9 (a square grid, so the aspect check passes)
# pending-fix: yes
# expect-rc: 2
# expect: needs about
# cmd: run
# timeout: 10
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 1.0e9, ny: 1.0e9}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
output: {plots: false}
