# note: a symmetry plane (mirrored layers) holds ux, ry and rz only: the plate can still slide
# along it and turn about it (its fixed layer DOFs are not zeros but copies of the partners)
# expect-rc: 2
# expect: rigid-body motions are left free
# cmd: run
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.1
  supports: [{edge: left, mirror: [ux, ry, rz]}]
loads:
  - {type: edge_load, edge: right, force_per_length: [1.0e3, 0, 0]}
output: {plots: false}
