material: {E: 200.0e9, nu: 0.3}
shell:
  name: cyl
  thickness: 0.01
  geometry: {type: mesh, points: nodes, file: cylinder_panel_10x10.msh, clamped_groups: [clamp]}
loads:
  - {type: edge_load, edge: free_edge, force_per_length: [0, 0, -1.0]}
