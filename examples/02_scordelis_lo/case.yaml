# Scordelis–Lo roof (MacNeal–Harder shell obstacle course): a cylindrical roof under self-weight,
# rigid diaphragms at the curved ends, straight edges free. Reference: vertical displacement at
# the mid-point of a free edge 0.3024 (consistent units; here read as SI: m, N, Pa).
name: scordelis_lo
description: "R = 25, L = 50, 40 deg half-angle, t = 0.25, E = 4.32e8, nu = 0, weight 90 per area"
material: {E: 4.32e8, nu: 0.0}
model: {horizon_factor: 3.015}
shell:
  # Axis along x; angle measured from +y toward +z, so 90 deg is the crown (top).
  geometry: {type: cylinder_panel, radius: 25.0, angle: [50.0, 130.0], length: 50.0,
             n_axial: 45, n_hoop: 32}
  thickness: 0.25
  # Rigid diaphragms: fictitious layers beyond the curved ends mirror the roof next to them,
  # antisymmetrically in uy, uz and rx (which vanish on the end section, as a diaphragm rigid in
  # its plane imposes) and symmetrically in ux, ry, rz (free: warping and the wall's bending
  # rotation). Fixed layers ({dofs: [uy, uz]}) would also clamp the wall's bending over the
  # δ-wide strip; docs/verification.md compares both.
  supports:
    - {edge: axial_min, mirror: [uy, uz, rx]}
    - {edge: axial_max, mirror: [uy, uz, rx]}
# The diaphragms leave the roof free to slide along x: fix ux at the crown of the mid-span
# section, where it is zero by symmetry (removes the rigid translation only).
constraints:
  - {at: [25.0, 0.0, 25.0], dofs: [ux]}
loads:
  - {type: body_force, value: [0.0, 0.0, -90.0]}
solver: {type: implicit}
output: {plots: true}
