# Seed §7.1 / App. F.1 plate at L/h = 1000 (h = 0.001 m), edge loads 1e2 N/m: the thinnest
# variant, where δ = 3.015 Δx = 0.02 m is 20 h at N = 150 (shear locking of the bond model).
# Units: SI (m, N, Pa). Reference: CalculiX S8R (tests/reference/flat_shell_L1000_ccx.csv).
name: flat_shell_very_thin
description: "Nguyen & Oterkus §7.1 plate, L = W = 1 m, h = 0.001 m (L/h = 1000)"
material: {E: 200.0e9, nu: 0.45}
model: {horizon_factor: 3.015, k0: 1.0}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 150, ny: 150}
  thickness: 0.001
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [1.0e2, 0.0, -1.0e2]}
solver: {type: implicit}
output: {plots: true}
