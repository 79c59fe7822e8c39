# A mesh case (tools/fuzz.sh puts the tests/data meshes in the fuzzer's working folder).
material: {E: 200.0e9, nu: 0.27}
shell:
  geometry: {type: mesh, file: cylinder_panel_20x20_clamp4.msh, clamped_groups: [clamp], orientation_point: [0.4, 0, 0]}
  thickness: 0.1
  horizon_spacing: 0.0394
loads:
  - {type: edge_load, edge: free_edge, force_per_length: [0, 0, -1.0e7]}
