# expect-rc: 2
# expect: loads.0.density
# expect: must be positive
# cmd: check
material: {E: 55.0e9, nu: 0.35, rho: 2050.0}
shell:
  geometry: {type: revolution, r: "0.05*cos(t)", z: "0.05*sin(t)",
             t: [-1.5707963267948966, 1.5707963267948966], n_phi: 16, n_t: 8}
  thickness: 3.5e-4
loads:
  - {type: fluid_inertia, density: 0, acceleration: [0, 0, 100.0]}
constraints:
  - {at: [0, 0, -0.05], dofs: all}
output: {plots: false}
