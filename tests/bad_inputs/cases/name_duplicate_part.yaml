# expect-rc: 2
# expect: parts.1.name
# expect: duplicate part name 'a'
# cmd: check
material: {E: 200.0e9, nu: 0.3}
parts:
  - {name: a, geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}, thickness: 0.1, clamped: [left]}
  - {name: a, geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10, origin: [1, 0, 0]}, thickness: 0.1}
output: {plots: false}
