# Seed §7.1 / App. F.1: the thin variant, L/h = 100 (h = 0.01 m), edge loads 1e2 N/m.
# Units: SI (m, N, Pa). Reference: CalculiX S8R (tests/reference/flat_shell_L100_ccx.csv).
name: flat_shell_thin
description: "Nguyen & Oterkus §7.1 thin variant, L = W = 1 m, h = 0.01 m (L/h = 100)"
material: {E: 200.0e9, nu: 0.45}
model: {horizon_factor: 3.015}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 150, ny: 150}
  thickness: 0.01
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [1.0e2, 0.0, -1.0e2]}
solver: {type: implicit}
output: {plots: true}
