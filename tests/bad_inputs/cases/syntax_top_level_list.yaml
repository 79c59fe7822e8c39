# expect-rc: 2
# expect: syntax_top_level_list.yaml
# expect: expected a YAML map
# cmd: check
- material: {E: 200.0e9, nu: 0.3}
- shell: {}
