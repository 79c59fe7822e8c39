# expect-rc: 2
# expect: shell.geometry
# expect: needs at least as many rows as layers
# A clamped edge of the default formulation is mirrored layers: 6 hoop rows cannot mirror the
# 10 layers that δ (from the 0.13 m axial spacing) needs across the 0.044 m hoop cells.
material: {E: 200.0e9, nu: 0.27}
shell:
  geometry: {type: cylinder_panel, radius: 1.0, angle: [75.0, 90.0], length: 0.7907,
             n_axial: 6, n_hoop: 6}
  thickness: 0.1
  clamped: [angle_min]
loads:
  - {type: edge_load, edge: angle_max, force_per_length: [0.0, 0.0, -1.0e7]}
output: {plots: false}
