# note: the message must name the file once (not "FILE: FILE: loads.0.history")
# expect-rc: 2
# expect: combo_load_history_implicit.yaml: loads.0.history
# expect: quasi_static
# reject: .yaml: /
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3], history: [[0, 0], [1, 1]]}
output: {plots: false}
