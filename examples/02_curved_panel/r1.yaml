# Seed §7.2 with R = 1 m (the arc is 0.262 m, so 50 points around it keep square cells): a curved (cylindrical) shell panel, clamped along one generator, line load on the
# other. Our reading of the seed's figure: axis along x, points (x, R cos θ, R sin θ), the panel
# spans θ = 75°..90° (clamped at 75°, loaded at 90° = top, y = 0, z = R), L = 0.7907 m.
# Units: SI. Reference: CalculiX S8R (tests/reference/curved_panel_R1_ccx.csv).
name: curved_panel_R1
description: "Nguyen & Oterkus §7.2, R = 1 m, h = 0.1 m, clamped at 75 deg, pz = -1e7 N/m at 90 deg"
material: {E: 200.0e9, nu: 0.27}
model: {horizon_factor: 3.015}
shell:
  geometry: {type: cylinder_panel, radius: 1.0, angle: [75.0, 90.0], length: 0.7907,
             n_axial: 150, n_hoop: 50}
  thickness: 0.1
  clamped: [angle_min]
loads:
  - {type: edge_load, edge: angle_max, force_per_length: [0.0, 0.0, -1.0e7]}
solver: {type: implicit}
output: {plots: true}
