name: precracked_plate_45
description: >
  Seed §7.5, case 2: a steel plate 0.8 × 0.6 × 0.01 m with a central crack of length
  2a = W/10 = 0.06 m at 45° to the x axis, clamped on the left edge (three fictitious layers)
  and bent by an increasing transverse displacement w of the right edge.
material: {E: 200.0e9, nu: 0.27, Gc: 22714.0}   # Gc = (1 − ν²) KIc² / E with KIc = 70 MPa √m
shell:
  geometry: {type: plate, length: 0.8, width: 0.6, spacing: 0.008, origin: [-0.4, -0.3, 0]}
  thickness: 0.01
  clamped: [left]
regions:
  # Not in the seed: at this spacing the lattice's bending strength (∝ sqrt(E Gc / Δx)) is
  # reached at the clamp (w ≈ 0.165 m) before the crack's energy release rate reaches Gc
  # (w ≈ 0.19 m at 90°, 0.23 m at 45°), and at a free edge near x = −0.05 m at w ≈ 0.26 m. Bonds
  # may therefore break only in the strip |x| < 0.05 m around the crack (README.md).
  - {where: "abs(x) >= 0.05", breakable: false}
cracks:
  - {from: [-0.0212132, -0.0212132, 0], to: [0.0212132, 0.0212132, 0]}
constraints:
  - {set: right, dofs: [uz], value: 1.0}   # w [m] = the history factor
solver:
  type: quasi_static
  # w: 0 → 0.20 m in 30 steps, then 0.20 → 0.32 m in steps of 4 mm.
  history: [[0, 0], [1, 0.20], [2, 0.32]]
  steps: 60
output:
  snapshots: [0.0, 1.3]
