# The §7.3 stiffened panel (case.yaml) with TWO stringers instead of four, for a CalculiX
# reference (tests/reference/stiffened_panel_ccx.csv, tools/fea/stiffened_panel_ccx.py).
# Panel R = 2 m, axis along x, θ = 75°..105°, axial length 1.0472 m, 150 × 150 points;
# two radial stringers of height 0.1057 m (20 rows; `edge_rows: [bottom]` puts the first row on
# the panel's mid-surface, so the rows are 0.1057/19.5 apart and the top row's cells end at the
# FEA's 0.1057 m: a plate `width` of 0.1057 × 20/19.5 = 0.10841 m) on the outer side at θ = 85.1° and 94.9°: the panel's hoop cell
# centres 75 + (j + ½)·0.2° for j = 50 and 99, so each stringer's base row is a panel row
# (joint points), symmetric about the crown 90°. All parts h = 0.1 m, E = 200 GPa, ν = 0.3.
# Panel edges and stringer ends clamped. Pressure 1 MPa pushing inward (toward −normal).
name: stiffened_panel_two_stringers
description: "R = 2 m panel, 2 radial stringers 0.1057 m at 85.1° and 94.9°, 1 MPa, clamped edges"
material: {E: 200.0e9, nu: 0.3}
parts:
  - name: panel
    geometry: {type: cylinder_panel, radius: 2.0, angle: [75.0, 105.0], length: 1.0472,
               n_axial: 150, n_hoop: 150}
    thickness: 0.1
    clamped: [axial_min, axial_max, angle_min, angle_max]
  - name: s1
    geometry: {type: plate, length: 1.0472, width: 0.10841, nx: 150, ny: 20,
               origin: [0.0, 0.1708338463, 1.992690592], edge_rows: [bottom], axis1: [1, 0, 0],
               axis2: [0.0, 0.08541692314, 0.9963452962]}
    thickness: 0.1
    clamped: [left, right]
  - name: s2
    geometry: {type: plate, length: 1.0472, width: 0.10841, nx: 150, ny: 20,
               origin: [0.0, -0.1708338463, 1.992690592], edge_rows: [bottom], axis1: [1, 0, 0],
               axis2: [0.0, -0.08541692314, 0.9963452962]}
    thickness: 0.1
    clamped: [left, right]
loads:
  - {type: pressure, set: panel, value: -1.0e6}
solver: {type: implicit}
output: {plots: true}
