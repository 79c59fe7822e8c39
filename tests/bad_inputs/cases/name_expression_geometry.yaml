# expect-rc: 2
# expect: shell.geometry.z
# expect: cannot evaluate
# expect: '0.1*s*u'
# cmd: check
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: parametric, x: "s", y: "t", z: "0.1*s*u", s: [0, 1], t: [0, 1],
             ns: 10, nt: 10}
  thickness: 0.1
  clamped: [s_min]
loads:
  - {type: edge_load, edge: s_max, force_per_length: [0, 0, -1.0e3]}
output: {plots: false}
