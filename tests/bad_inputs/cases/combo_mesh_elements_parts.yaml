# expect-rc: 2
# expect: shell.geometry.parts
# expect: points: nodes
# cmd: check
# copy: tests/data/t_junction.msh
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry:
    type: mesh
    file: t_junction.msh
    parts:
      - {name: flange, groups: [flange], thickness: 0.01}
output: {plots: false}
