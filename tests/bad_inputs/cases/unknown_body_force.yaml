# expect-rc: 2
# expect: loads.0.per
# expect: unknown key
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: body_force, value: [0, 0, -1.0], per: area}
output: {plots: false}
