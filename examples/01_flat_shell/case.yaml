# Seed §7.1: a square flat shell, clamped on the left edge, loaded on the right edge in +x and -z.
# Units: SI (m, N, Pa). Reference: CalculiX S8R (tests/reference/flat_shell_L10_ccx.csv).
name: flat_shell
description: "Nguyen & Oterkus §7.1, L = W = 1 m, h = 0.1 m (L/h = 10)"
material: {E: 200.0e9, nu: 0.45}
model: {horizon_factor: 3.015}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 150, ny: 150}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [1.0e7, 0.0, -1.0e7]}
solver: {type: implicit}
output: {plots: true}
