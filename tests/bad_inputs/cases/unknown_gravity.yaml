# expect-rc: 2
# expect: loads.0.g
# expect: unknown key
# cmd: check
material: {E: 200.0e9, nu: 0.3, rho: 7850}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: gravity, acceleration: [0, 0, -9.81], g: 9.81}
output: {plots: false}
