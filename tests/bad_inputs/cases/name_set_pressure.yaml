# expect-rc: 2
# expect: loads.0.set
# expect: no set named 'top_face'
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: pressure, value: 1.0e3, set: top_face}
output: {plots: false}
