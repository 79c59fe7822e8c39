# expect-rc: 2
# expect: shell.geometry.phi_steps
# expect: unknown key
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: revolution, r: "0.06*cos(t)", z: "0.1*sin(t)", t: [-1.2, 1.2],
             n_phi: 16, n_t: 8, phi_steps: 4}
  thickness: 0.002
  clamped: [t_min]
loads:
  - {type: pressure, value: 1.0e3}
output: {plots: false}
