# expect-rc: 2
# expect: type_scalar_for_list.yaml: loads
# expect: expected a list
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.1
  clamped: [left]
loads: edge_load
output: {plots: false}
