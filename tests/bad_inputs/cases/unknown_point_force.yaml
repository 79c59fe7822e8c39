# expect-rc: 2
# expect: loads.0.torque
# expect: unknown key
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: point_force, at: [1, 0.5, 0], force: [0, 0, -1.0], torque: [0, 0, 1]}
output: {plots: false}
