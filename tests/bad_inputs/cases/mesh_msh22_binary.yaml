# note: a binary MSH file is refused with the way to save it as ASCII
# expect-rc: 2
# expect: binary
# expect: ASCII
# cmd: check
# copy: tests/bad_inputs/data/binary22.msh
material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: mesh, file: binary22.msh}
  thickness: 0.1
output: {plots: false}
