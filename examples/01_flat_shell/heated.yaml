# A heated plate: the §7.1 plate's geometry (1 m × 1 m, h = 0.1 m), steel with E = 200 GPa,
# ν = 0.3, α = 1.2e-5 /K, clamped at x = 0 (all 6 DOFs), free elsewhere, no mechanical load.
# Temperature change uniform through the thickness with an in-plane gradient, ΔT = 100·y K:
# a membrane-only problem (the free plate would bend in its plane with curvature α·100 /m; the
# clamp restrains it). Units: SI (m, N, Pa, K).
# Reference: CalculiX S8R (tests/reference/heated_plate_ccx.csv, tools/fea/heated_plate_ccx.py).
name: heated_plate
description: "Clamped 1 m × 1 m plate, h = 0.1 m, ΔT = 100 y K (in-plane gradient), no load"
material: {E: 200.0e9, nu: 0.3, alpha: 1.2e-5}
model: {horizon_factor: 3.015, k0: 1.0}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 150, ny: 150}
  thickness: 0.1
  clamped: [left]
temperature: {expression: "100*y"}
solver: {type: implicit}
output: {plots: true}
