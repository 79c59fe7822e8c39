# expect-rc: 2
# expect: parts.0.material
# expect: no material named 'alu'
# expect: steel
# cmd: check
materials:
  steel: {E: 200.0e9, nu: 0.3}
material: {E: 200.0e9, nu: 0.3}
parts:
  - geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
    thickness: 0.1
    clamped: [left]
    material: alu
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
output: {plots: false}
