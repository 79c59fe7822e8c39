# note: a directory as the Gmsh mesh file
# pending-fix: yes
# expect-rc: 2
# expect: is a directory
# cmd: check
# setup: mesh_dir
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: mesh, file: mesh.msh, points: nodes}
  thickness: 0.1
loads:
  - {type: pressure, value: 1.0e3}
constraints:
  - {set: left, dofs: all}
output: {plots: false}
