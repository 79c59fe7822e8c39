# expect-rc: 2
# expect: shell.geometry.file
# expect: webb
# cmd: check
# copy: tests/data/t_junction.msh
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry:
    type: mesh
    file: t_junction.msh
    points: nodes
    parts:
      - {name: flange, groups: [flange], thickness: 0.01}
      - {name: web, groups: [webb], thickness: 0.01}
constraints:
  - {set: flange_edge, dofs: all}
output: {plots: false}
