# expect-rc: 2
# expect: shell.clamped
# expect: no edge 'left'
# expect: angle_min
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: cylinder_panel, radius: 3.0, angle: [75.0, 90.0], length: 0.7907,
             n_axial: 10, n_hoop: 10}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: edge_load, edge: angle_max, force_per_length: [0, 0, -1.0e3]}
output: {plots: false}
