name: double_torsion_displacement
description: >
  The double-torsion plate of examples/04_double_torsion under displacement control of the two
  load points (test b/d of the fracture issue): the crack grows steadily at a constant load,
  which LEFM gives as P = KIc / (Wm sqrt(3 (1 + nu) / (W t^3 tn psi))).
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
  - {at: [0.02335, 0.0018, 0], dofs: [uz], value: -1.0e-3}
  - {at: [0.03665, 0.0018, 0], dofs: [uz], value: -1.0e-3}
solver:
  type: quasi_static
  # Five small steps below the critical load, then steady growth.
  history: [[0, 0], [1, 0.03], [2, 0.22]]
  steps: 10
output: {plots: false, vtu: false}
