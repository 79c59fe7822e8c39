# expect-rc: 2
# expect: in_plane
# expect: must be 'consistent'
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.01
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [1.0e3, 0, 0], in_plane: spread}
output: {plots: false}
