name: griffith
# Test (a)/(d) of the fracture issue; docs/verification.md has the resolution study
# (pdshell run tests/data/griffith.yaml --set shell.geometry.nx=80 --set shell.geometry.ny=120).
description: Centre crack 2a = 0.4 m in a 1 m wide plate under remote tension (Griffith check)
material: {E: 200.0e9, nu: 0.3, Gc: 1000.0}
shell:
  geometry: {type: plate, length: 1.0, width: 1.5, nx: 40, ny: 60}
  thickness: 0.01
cracks:
  - {from: [0.3, 0.75, 0], to: [0.7, 0.75, 0]}
constraints:
  - {set: all, dofs: [uz, rx, ry]}
  - {set: bottom, dofs: [uy]}
  - {set: top, dofs: [uy], value: 2.0e-4}
  - {at: [0.5, 0, 0], dofs: [ux]}
solver: {type: quasi_static, steps: 60, history: [[0, 0], [1, 0.7], [2, 1.3]]}
output: {plots: false, vtu: false}
