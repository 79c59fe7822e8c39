# The seed's own quasi-static scheme for §7.4 (for comparison with case.yaml): the ADR state
# carries over from step to step and every load step runs one ADR iteration, then breaks bonds.
# 40 000 load steps: 15 000 up to 158 N and 25 000 down to 120 N, as in the seed; the time axis
# here is the step number (the seed's times map to steps: 17.079 s → 15 000, and on the way
# down t → 15 000 + 25 000 (t − 17.079)/(600 − 17.079) with our end time of 600 s).
name: double_torsion_seed_scheme
material: {E: 26.68e9, nu: 0.24, KIc: 0.644e6}
shell:
  geometry: {type: plate, length: 0.06, width: 0.18, nx: 50, ny: 150}
  thickness: 0.005
regions:
  - {where: "abs(x - 0.03) < 0.0012", thickness: 0.00248}
  - {where: "(x-0.0018)^2 + (y-0.0018)^2 < 0.0025^2 || (x-0.0582)^2 + (y-0.0018)^2 < 0.0025^2", breakable: false}
  - {where: "(x-0.0018)^2 + (y-0.1782)^2 < 0.0025^2 || (x-0.0582)^2 + (y-0.1782)^2 < 0.0025^2", breakable: false}
  - {where: "(x-0.0234)^2 + (y-0.0018)^2 < 0.0025^2 || (x-0.0366)^2 + (y-0.0018)^2 < 0.0025^2", breakable: false}
cracks:
  - {from: [0.03, -0.001, 0], to: [0.03, 0.0036, 0]}
constraints:
  - {at: [0.0018, 0.0018, 0], dofs: [uz, ux, uy]}
  - {at: [0.0582, 0.0018, 0], dofs: [uz, ux, uy]}
  - {at: [0.0018, 0.1782, 0], dofs: [uz, ux]}
  - {at: [0.0582, 0.1782, 0], dofs: [uz, ux]}
loads:
  - {type: point_force, at: [0.02335, 0.0018, 0], force: [0, 0, -0.5]}
  - {type: point_force, at: [0.03665, 0.0018, 0], force: [0, 0, -0.5]}
solver:
  type: quasi_static
  inner: adr_steps
  iterations_per_step: 1
  history: [[0, 0], [15000, 158], [40000, 120]]   # step → F [N]
  steps: 40000
output:
  series_every: 1000
  # The seed's Fig. 40 times as steps: 17.079, 22.794, 88.425, 247.989, 567.116 s.
  snapshots: [15000, 15245, 18060, 24903, 38590]
