# expect-rc: 2
# expect: loads.0.acceleration
# expect: closed
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: fluid_inertia, density: 1000.0, acceleration: [0, 0, -100.0]}
output: {plots: false}
