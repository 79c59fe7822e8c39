# A per-node mesh of two joined parts (tools/fuzz.sh puts the tests/data meshes in the fuzzer's
# working folder).
materials:
  steel: {E: 200.0e9, nu: 0.3}
  alu: {E: 70.0e9, nu: 0.33}
shell:
  material: steel
  geometry:
    type: mesh
    points: nodes
    file: t_junction.msh
    parts:
      - {name: flange, groups: [flange], thickness: 0.02}
      - {name: web, groups: [web], thickness: 0.01, material: alu}
loads:
  - {type: edge_load, edge: web.web_top, force_per_length: [0, 0, 2.0]}
