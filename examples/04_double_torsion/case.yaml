name: double_torsion
description: >
  Seed §7.4: double-torsion test of a grooved marble plate (180 × 60 × 5 mm, groove 2.48 mm
  thick and 2.4 mm wide along x = W/2, notch 3.6 mm), on four balls near the corners, loaded by
  two points at the notched end with the seed's force history (158 N at 17.079 s, then down to
  120 N). Our readings of the illegible details are in README.md.
material: {E: 26.68e9, nu: 0.24, KIc: 0.644e6}
shell:
  geometry: {type: plate, length: 0.06, width: 0.18, nx: 50, ny: 150}
  thickness: 0.005
regions:
  - {where: "abs(x - 0.03) < 0.0012", thickness: 0.00248}   # the groove (trough)
  # No-fail zones (radius 2.5 mm) around the balls and the load points: a point load on a
  # lattice concentrates the strain on a few bonds, which would otherwise break under the load.
  - {where: "(x-0.0018)^2 + (y-0.0018)^2 < 0.0025^2 || (x-0.0582)^2 + (y-0.0018)^2 < 0.0025^2", breakable: false}
  - {where: "(x-0.0018)^2 + (y-0.1782)^2 < 0.0025^2 || (x-0.0582)^2 + (y-0.1782)^2 < 0.0025^2", breakable: false}
  - {where: "(x-0.0234)^2 + (y-0.0018)^2 < 0.0025^2 || (x-0.0366)^2 + (y-0.0018)^2 < 0.0025^2", breakable: false}
cracks:
  - {from: [0.03, -0.001, 0], to: [0.03, 0.0036, 0]}         # the notch, a = 3.6 mm
constraints:
  # Four steel balls 1.2 mm in from the corners: the nearest material points (1.8 mm in).
  - {at: [0.0018, 0.0018, 0], dofs: [uz, ux, uy]}
  - {at: [0.0582, 0.0018, 0], dofs: [uz, ux, uy]}
  - {at: [0.0018, 0.1782, 0], dofs: [uz, ux]}
  - {at: [0.0582, 0.1782, 0], dofs: [uz, ux]}
loads:
  # Two load points at x = Wn = 23.35 mm and W − Wn (nearest points 23.4, 36.6 mm), y = 1.8 mm;
  # F is the total force (F/2 on each point); the history scales it.
  - {type: point_force, at: [0.02335, 0.0018, 0], force: [0, 0, -0.5]}
  - {type: point_force, at: [0.03665, 0.0018, 0], force: [0, 0, -0.5]}
solver:
  type: quasi_static
  # F(t) [N] (factor × 1 N): 0 → 158 N at 17.079 s, then down to 120 N at 600 s (our reading).
  history: [[0, 0], [17.079, 158], [600, 120]]
  steps: 4000         # 0.15 s per step
  max_rounds: 2000    # under force control the crack may run the whole groove in one step
output:
  series_every: 5
  # The seed's times (Fig. 40) and two before the critical load; the final state is added.
  snapshots: [5.0, 6.5, 17.079, 22.794, 88.425, 247.989, 567.116]
