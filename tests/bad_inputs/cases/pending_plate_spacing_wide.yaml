# note: 10 x 1e6 points from spacing (~32 GB: --max-memory 4 makes the refusal independent of the machine)
# pending-fix: yes
# expect-rc: 2
# expect: needs about
# cmd: run
# args: --max-memory 4
# timeout: 10
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0e5, spacing: 0.1}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
output: {plots: false}
