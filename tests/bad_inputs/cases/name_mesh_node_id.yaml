# note: an unknown mesh node id names the key and the id
# expect-rc: 2
# expect: constraints.0.nodes
# expect: no node 999
# expect: rect_4x3_quads.msh
# cmd: check
# copy: tests/data/rect_4x3_quads.msh
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: mesh, points: nodes, file: rect_4x3_quads.msh}
  thickness: 0.1
constraints:
  - {nodes: [101, 999], dofs: [all]}
output: {plots: false}
