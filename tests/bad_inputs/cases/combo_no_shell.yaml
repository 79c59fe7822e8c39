# expect-rc: 2
# expect: combo_no_shell.yaml: shell
# expect: missing required section 'shell'
# cmd: check
material: {E: 200.0e9, nu: 0.3}
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
output: {plots: false}
