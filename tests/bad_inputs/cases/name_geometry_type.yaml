# expect-rc: 2
# expect: shell.geometry.type
# expect: unknown geometry type 'sphere'
# expect: plate
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: sphere, radius: 1.0}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
output: {plots: false}
