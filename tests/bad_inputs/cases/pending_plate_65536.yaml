# note: 4.3e9 points: refused with the memory estimate
# pending-fix: yes
# expect-rc: 2
# expect: shell.geometry
# expect: needs about
# cmd: check
# timeout: 10
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 65536, ny: 65536}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
output: {plots: false}
