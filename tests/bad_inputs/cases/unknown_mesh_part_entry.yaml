# expect-rc: 2
# expect: shell.geometry.parts.1.colour
# expect: unknown key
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
      - {name: web, groups: [web], thickness: 0.01, colour: red}
constraints:
  - {set: flange_edge, dofs: all}
output: {plots: false}
