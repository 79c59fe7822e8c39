# expect-rc: 2
# expect: shell.geometry.n_t
# expect: at least 1
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: revolution, r: "0.06*cos(t)", z: "0.1*sin(t)", t: [-1.2, 1.2],
             n_phi: 16, n_t: 0}
  thickness: 0.002
  clamped: [t_min]
loads:
  - {type: pressure, value: 1.0e3}
output: {plots: false}
